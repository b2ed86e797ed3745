"""`python -m sim` / `offboard-sim`: the bundled PX4 stand-in (docs/SIMULATOR.md, docs/CONTRACTS.md)."""
from __future__ import annotations

import argparse
import json
import signal
import sys

from offboard.config import ConfigError
from offboard.spin import DEFAULT_SPIN_S
from sim.estimator import MODELS as ESTIMATORS
from sim.params import ParamError, parse_cli_param


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="offboard-sim", description="PX4-like MAVLink vehicle over UDP")
    ap.add_argument("--api-port", type=int, default=14540, help="offboard API link sends to this port (0: none)")
    ap.add_argument("--api-listen", type=int, default=14580, help="offboard API link listens here (0: any free)")
    ap.add_argument("--gcs-port", type=int, default=14550, help="GCS link sends to this port (0: none)")
    ap.add_argument("--gcs-listen", type=int, default=18570, help="GCS link listens here (0: any free)")
    ap.add_argument("--host", default="127.0.0.1", help="address to bind and send to")
    ap.add_argument("--map", default=None, help="obstacle map: a bundled map's name, a YAML file, a "
                    "RotorPy world .json, or a point cloud .ply/.xyz/.csv")
    ap.add_argument("--voxel", type=float, default=None,
                    help="point-cloud maps: voxel size in metres (default 0.25)")
    ap.add_argument("--vehicle", default="px4_sih_quadx", help="a bundled vehicle's name (configs/vehicles/NAME.yaml) or a file")
    ap.add_argument("--start", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("X", "Y", "Z"),
                    help="start position in the map's frame (ENU without a map)")
    ap.add_argument("--airborne", action="store_true", help="start hovering at --start in Hold, armed")
    ap.add_argument("--lockstep", action="store_true", help="simulated time advances only with setpoints")
    ap.add_argument("--lockstep-spin-us", type=float, default=DEFAULT_SPIN_S * 1e6, metavar="US",
                    help="lockstep: poll this long for the next setpoint before blocking, while a core "
                         f"is free (0: always block; default {DEFAULT_SPIN_S * 1e6:g})")
    ap.add_argument("--truth-log", default=None, metavar="FILE.csv", help="write the truth log here")
    ap.add_argument("--exit-with-parent", action="store_true",
                    help="exit when the process that started it is gone (the companion's launcher sets it)")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="set a PX4 parameter")
    ap.add_argument("--estimator", choices=ESTIMATORS, default=None,
                    help="what telemetry reports: the truth (off) or truth + PX4 EKF2-like errors "
                         "(px4_sih; px4_sih_boots adds EKF2's heading offset across boots); "
                         "default: the vehicle's sim.estimator")
    ap.add_argument("--estimator-seed", type=int, default=1, metavar="N", help="seed of the estimator errors")
    ap.add_argument("--no-odometry", action="store_true",
                    help="a vehicle without ODOMETRY (331): refused, never sent (the companion's fallback)")
    se = ap.add_argument_group("sensors (sim/sensing.py, docs/SENSING.md)")
    se.add_argument("--sense", choices=("range", "depth", "both"), default=None,
                    help="the sensors the vehicle carries: a 72-bin planar range sensor, a depth camera, or both")
    se.add_argument("--sensor-port", type=int, default=0, help="send their streams to this port on --host")
    se.add_argument("--sensor-noise", type=float, default=None, metavar="FRAC", help="range-proportional noise sigma")
    se.add_argument("--sensor-dropout", type=float, default=None, metavar="P", help="probability of no return per ray")
    se.add_argument("--sensor-latency-ms", type=float, default=None, metavar="MS", help="capture to send")
    se.add_argument("--sensor-fov", type=float, default=None, metavar="DEG", help="horizontal field of view")
    se.add_argument("--sensor-rate", type=float, default=None, metavar="HZ",
                    help="frames or scans a second (default: the sensor's, 15 Hz depth, 10 Hz range)")
    se.add_argument("--sensor-seed", type=int, default=0, help="seed of the sensors' noise and dropouts")
    r = ap.add_argument_group("robustness (docs/ROBUSTNESS.md)")
    r.add_argument("--fault-in", default="", metavar="SPEC",
                   help="faults on datagrams to the vehicle: loss=P,burst=N,delay_ms=D,jitter_ms=J,dup=P,reorder=P")
    r.add_argument("--fault-out", default="", metavar="SPEC", help="faults on datagrams from the vehicle (same keys)")
    r.add_argument("--outage", action="append", default=[], metavar="[offboard+]START:DURATION",
                   help="drop everything both ways for DURATION s from START s of wall time after start "
                        "(offboard+START: after the vehicle first entered OFFBOARD)")
    r.add_argument("--fault-seed", type=int, default=0, help="seed of the fault pattern")
    r.add_argument("--thrust-loss", default=None, metavar="AT_S[:DURATION_S]",
                   help="vehicle fault: every motor stops at simulated time AT_S (for DURATION_S, default for good)")
    r.add_argument("--fault-delay-clock", choices=("auto", "wall", "sim"), default="auto",
                   help="delays in wall time, or (lockstep) as simulated-time setpoint latency; auto: "
                        "wall in real time, sim in lockstep")
    r.add_argument("--fault-links", default="api", help="links the faults apply to: api, gcs or api,gcs")
    r.add_argument("--signing-key", metavar="FILE", help="MAVLink 2 signing key (32 bytes; mode 600)")
    r.add_argument("--require-signing", action="store_true",
                   help="drop every frame that is unsigned, wrongly signed or replayed")
    r.add_argument("--accept-sysid", type=int, action="append", default=[], metavar="N",
                   help="accept commands/setpoints/param sets only from these system ids (default any but 1/1)")
    r.add_argument("--accept-compid", type=int, action="append", default=[], metavar="N",
                   help="... and only from these component ids")
    w = ap.add_argument_group("wind (offboard/wind.py, docs/SIMULATOR.md)")
    w.add_argument("--wind", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("N", "E", "D"),
                   help="steady air velocity, NED m/s (drag acts on v - wind)")
    w.add_argument("--turbulence", default="0", metavar="SIGMA|LEVEL",
                   help="Dryden turbulence (MIL-F-8785C): horizontal sigma m/s, or light|moderate|severe")
    w.add_argument("--wind-seed", type=int, default=0, help="seed of the turbulence")
    w.add_argument("--wind-altitude", type=float, default=5.0, metavar="M",
                   help="height for the turbulence scale lengths and intensity ratio (default 5 m)")
    return ap


def _robustness(args) -> dict:
    """Parsed robustness options; raises ValueError subclasses with a message naming the flag."""
    from mavlink_px4 import signing
    from sim import faults
    kw = {"fault_in": faults.parse_spec(args.fault_in, "--fault-in"),
          "fault_out": faults.parse_spec(args.fault_out, "--fault-out"),
          "outages": [faults.parse_outage(o) for o in args.outage], "fault_seed": args.fault_seed,
          "fault_delay_clock": args.fault_delay_clock,
          "accept_sysids": tuple(args.accept_sysid), "accept_compids": tuple(args.accept_compid)}
    if args.thrust_loss:
        kw["thrust_loss_at_s"], kw["thrust_loss_s"] = faults.parse_thrust_loss(args.thrust_loss)
    links = tuple(x.strip() for x in args.fault_links.split(",") if x.strip())
    if not links or set(links) - {"api", "gcs"}:
        raise faults.FaultError(f"--fault-links {args.fault_links!r}: expected api, gcs or api,gcs")
    kw["fault_links"] = links
    if args.require_signing and not args.signing_key:
        raise faults.FaultError("--require-signing needs --signing-key FILE")
    if args.signing_key:
        kw["signing_key"] = signing.load_key(args.signing_key)
        kw["require_signing"] = args.require_signing
    return kw


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    for port_name in ("api_port", "api_listen", "gcs_port", "gcs_listen"):
        v = getattr(args, port_name)
        if not 0 <= v <= 65535:
            print(f"offboard-sim: error: --{port_name.replace('_', '-')} {v}: not a UDP port", file=sys.stderr)
            return 2
    if not 0.0 <= args.lockstep_spin_us < 1e6:
        print(f"offboard-sim: error: --lockstep-spin-us {args.lockstep_spin_us:g}: must be in [0, 1e6)", file=sys.stderr)
        return 2
    from sim.app import SimConfig, Simulator
    try:
        params = [parse_cli_param(p) for p in args.param]
        try:
            robust = _robustness(args)
        except ValueError as exc:
            print(f"offboard-sim: error: {exc}", file=sys.stderr)
            return 2
        cfg = SimConfig(**robust, vehicle=args.vehicle, map=args.map, voxel=args.voxel, start=tuple(args.start), airborne=args.airborne,
                        lockstep=args.lockstep, lockstep_spin_s=args.lockstep_spin_us * 1e-6, truth_log=args.truth_log, host=args.host,
                        api_port=args.api_port, api_listen=args.api_listen, gcs_port=args.gcs_port,
                        gcs_listen=args.gcs_listen, params=params, wind_ned=tuple(args.wind),
                        turbulence=args.turbulence, wind_seed=args.wind_seed,
                        wind_altitude_m=args.wind_altitude, estimator=args.estimator,
                        estimator_seed=args.estimator_seed, odometry=not args.no_odometry,
                        sense=args.sense, sensor_port=args.sensor_port, sensor_noise=args.sensor_noise,
                        sensor_dropout=args.sensor_dropout,
                        sensor_latency_s=None if args.sensor_latency_ms is None else args.sensor_latency_ms / 1000.0,
                        sensor_fov_deg=args.sensor_fov, sensor_rate_hz=args.sensor_rate, sensor_seed=args.sensor_seed,
                        exit_with_parent=args.exit_with_parent)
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
