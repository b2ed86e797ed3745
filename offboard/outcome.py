"""Flight outcomes, the one list: a mission's (with the CLI exit codes they map to, docs/COMPANION.md
"Exit codes") and the few only a batch row can have (docs/BATCH.md, "Results"): no other module
spells an outcome."""
from __future__ import annotations

from enum import Enum


class Outcome(str, Enum):
    REACHED = "reached"                  # goal reached; vehicle left holding (PX4 Hold)
    LANDED = "landed"                    # goal reached, then landed as asked
    HELD = "held"                        # daemon: Hold asked by its operator
    CONFIG_ERROR = "config_error"        # bad input: file, field, goal inside an obstacle...
    CONNECT_FAILED = "connect_failed"    # no autopilot heartbeat / no local position in time
    REFUSED = "refused"                  # PX4 refused OFFBOARD or the arm
    CLEARANCE = "clearance_below_margin"
    STALE = "stale_telemetry"            # streaming stopped: PX4's own failsafe takes over
    PILOT_OVERRIDE = "pilot_override"    # the mode left OFFBOARD: commanding stopped at once
    LINK_LOST = "link_lost"              # no heartbeat either
    TIMEOUT = "timeout"
    CLIMB_TIMEOUT = "climb_timeout"      # never settled at the take-off point: Hold requested
    LAW_FAULT = "law_fault"              # the law refused the state (inside an obstacle, non-finite)
    INTERRUPTED = "interrupted"          # SIGINT/SIGTERM: Hold requested, then exit
    SIM_FAILED = "sim_failed"            # the bundled simulator did not start
    NO_ROUTE = "no_route"                # refused before take-off: no collision-free route at the margin
    PREFLIGHT_REFUSED = "preflight_refused"   # PX4's parameters make offboard flight unsafe: nothing sent
    CRASHED = "crashed"                  # disarmed while airborne, or touched the ground in flight
    STALLED = "stalled"                  # no progress toward the goal, and replanning did not help: Hold
    ENVELOPE = "envelope_exceeded"       # the law's rates saturated near a surface for envelope_abort_s: Hold
    # a batch row's only (never a command's exit): the batch runner's verdict on the whole flight
    COLLISION = "collision"              # the simulator's truth touched an obstacle (over the flight's own outcome)
    FLY_FAILED = "fly_failed"            # the mavlink runner's `offboard fly` wrote no summary
    WALL_TIMEOUT = "wall_timeout"        # ... or ran over the runner's wall-clock limit, and was killed
    ERROR = "error"                      # the runner raised (the batch goes on)


BATCH_ONLY = frozenset({Outcome.COLLISION, Outcome.FLY_FAILED, Outcome.WALL_TIMEOUT, Outcome.ERROR})


EXIT_CODES = {
    Outcome.REACHED: 0, Outcome.LANDED: 0, Outcome.HELD: 0, Outcome.CONFIG_ERROR: 2, Outcome.CONNECT_FAILED: 3,
    Outcome.REFUSED: 4, Outcome.CLEARANCE: 5, Outcome.STALE: 6, Outcome.PILOT_OVERRIDE: 7,
    Outcome.LINK_LOST: 8, Outcome.TIMEOUT: 9, Outcome.LAW_FAULT: 10, Outcome.SIM_FAILED: 11,
    Outcome.CLIMB_TIMEOUT: 12, Outcome.NO_ROUTE: 13, Outcome.PREFLIGHT_REFUSED: 14, Outcome.CRASHED: 15,
    Outcome.STALLED: 16, Outcome.ENVELOPE: 17,
    Outcome.INTERRUPTED: 130,
}


def exit_code(outcome: Outcome) -> int:
    return EXIT_CODES[outcome]
