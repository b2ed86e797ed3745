"""`offboard goto|hold|status|reload-map`: clients of the daemon's control socket."""
from __future__ import annotations

import json
import sys

from .control import ControlError, default_address, request


def run_client(a) -> int:
    addr = a.control or default_address()
    if a.command == "goto":
        req = {"cmd": "goto", "goal": list(a.goal)}
    elif a.command == "reload-map":
        req = {"cmd": "reload_map"}
    else:
        req = {"cmd": a.command}
    try:
        reply = request(addr, req, a.timeout)
    except ControlError as exc:
        print(f"offboard {a.command}: error: {exc}", file=sys.stderr)
        return 3
    print(json.dumps(reply))
    if not reply.get("ok"):
        print(f"offboard {a.command}: refused: {reply.get('error')}", file=sys.stderr)
        return 2
    return 0
