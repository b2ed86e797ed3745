"""Exceptions of the control law. It raises these instead of ever returning a non-finite value."""


class ControlLawError(ArithmeticError):
    """The law cannot produce a valid command for this state."""


class InsideObstacleError(ControlLawError):
    """The position is on or inside an obstacle: the steering gain is singular there."""


class NonFiniteStateError(ControlLawError):
    """A state input (position, velocity, attitude, thrust) is NaN or infinite."""


class NonFiniteCommandError(ControlLawError):
    """The command came out NaN or infinite (should not happen for a finite state)."""
