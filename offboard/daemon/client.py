"""`offboard goto|path|hold|status|reload-map`: clients of the daemon's control socket."""
from __future__ import annotations

import json
import sys

from .control import ControlError, default_address, request


def run_client(a) -> int:
    addr = a.control or default_address()
    if a.command == "goto":
        req = {"cmd": "goto", "goal": list(a.goal)}
    elif a.command == "path":
        v = list(a.waypoints)
        if len(v) % 3:
            print("offboard path: error: waypoints come as X Y Z triples", file=sys.stderr)
            return 2
        req = {"cmd": "path", "waypoints": [v[k:k + 3] for k in range(0, len(v), 3)]}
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
