"""`python -m sim` / `offboard-sim`: the bundled PX4 stand-in (docs/SIMULATOR.md, docs/CONTRACTS.md)."""
from __future__ import annotations

import argparse
import json
import signal
import sys

from offboard.config import ConfigError
from sim.params import ParamError, parse_cli_param


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="offboard-sim", description="PX4-like MAVLink vehicle over UDP")
    ap.add_argument("--api-port", type=int, default=14540, help="offboard API link sends to this port (0: none)")
    ap.add_argument("--api-listen", type=int, default=14580, help="offboard API link listens here (0: any free)")
    ap.add_argument("--gcs-port", type=int, default=14550, help="GCS link sends to this port (0: none)")
    ap.add_argument("--gcs-listen", type=int, default=18570, help="GCS link listens here (0: any free)")
    ap.add_argument("--host", default="127.0.0.1", help="address to bind and send to")
    ap.add_argument("--map", default=None, help="obstacle map file (configs/maps/*.yaml)")
    ap.add_argument("--vehicle", default="px4_sih_quadx", help="vehicle name (configs/vehicles/NAME.yaml) or file")
    ap.add_argument("--start", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("X", "Y", "Z"),
                    help="start position in the map's frame (ENU without a map)")
    ap.add_argument("--airborne", action="store_true", help="start hovering at --start in Hold, armed")
    ap.add_argument("--lockstep", action="store_true", help="simulated time advances only with setpoints")
    ap.add_argument("--truth-log", default=None, metavar="FILE.csv", help="write the truth log here")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="set a PX4 parameter")
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    for port_name in ("api_port", "api_listen", "gcs_port", "gcs_listen"):
        v = getattr(args, port_name)
        if not 0 <= v <= 65535:
            print(f"offboard-sim: error: --{port_name.replace('_', '-')} {v}: not a UDP port", file=sys.stderr)
            return 2
    from sim.app import SimConfig, Simulator
    try:
        params = [parse_cli_param(p) for p in args.param]
        cfg = SimConfig(vehicle=args.vehicle, map=args.map, start=tuple(args.start), airborne=args.airborne,
                        lockstep=args.lockstep, truth_log=args.truth_log, host=args.host,
                        api_port=args.api_port, api_listen=args.api_listen, gcs_port=args.gcs_port,
                        gcs_listen=args.gcs_listen, params=params)
        sim = Simulator(cfg)
    except ConfigError as exc:
        print(f"offboard-sim: error: {exc}", file=sys.stderr)
        return 2
    except ParamError as exc:
        print(f"offboard-sim: error: --param {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"offboard-sim: error: {exc.strerror or exc} ({args.host}, ports {args.api_listen}/"
              f"{args.gcs_listen}, truth log {args.truth_log})", file=sys.stderr)
        return 2

    def _stop(signum, frame):
        sim.stop = True

    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)
    try:
        sim.run()
    finally:
        sim.close()
        print(json.dumps(sim.summary()), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
