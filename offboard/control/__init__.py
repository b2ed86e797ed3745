"""The control law as a pure library: state in, command out (docs/CONTRACTS.md)."""
from .errors import (ControlLawError, InsideObstacleError, NonFiniteCommandError,
                     NonFiniteStateError)
from .law import (LawParams, RateCommand, TorqueCommand, integrate_f_hat, lyapunov_v2,
                  rate_command, rate_command_reference, torque_command,
                  torque_command_reference, warm_up)
from .obstacles import ObstacleParams, ObstacleSet, gyro_terms

__all__ = ["ControlLawError", "InsideObstacleError", "NonFiniteCommandError",
           "NonFiniteStateError", "LawParams", "RateCommand", "TorqueCommand", "integrate_f_hat",
           "lyapunov_v2", "rate_command", "rate_command_reference", "torque_command",
           "torque_command_reference", "warm_up", "ObstacleParams", "ObstacleSet",
           "gyro_terms"]
