"""`offboard goto|path|hold|status|reload-map`: clients of the daemon's control socket."""
from __future__ import annotations

import json
import sys

from .control import ControlError, default_address, request


def run_client(o) -> int:
    addr = o.control or default_address()
    if o.command == "goto":
        req = {"cmd": "goto", "goal": list(o.goal)}
    elif o.command == "path":
        v = list(o.waypoints)
        if len(v) % 3:
            print("offboard path: error: waypoints come as X Y Z triples", file=sys.stderr)
            return 2
        req = {"cmd": "path", "waypoints": [v[k:k + 3] for k in range(0, len(v), 3)]}
    elif o.command == "reload-map":
        req = {"cmd": "reload_map"}
    else:
        req = {"cmd": o.command}
    try:
        reply = request(addr, req, o.timeout)
    except ControlError as exc:
        print(f"offboard {o.command}: error: {exc}", file=sys.stderr)
        return 3
    print(json.dumps(reply))
    if not reply.get("ok"):
        print(f"offboard {o.command}: refused: {reply.get('error')}", file=sys.stderr)
        return 2
    return 0
