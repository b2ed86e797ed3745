"""Where a flight starts decides whether the law climbs first: a vehicle found armed and hovering
just above the ground climbs to its take-off point before it flies (runner LOW_START_M)."""
import json

from harness import CONFIGS, Sim, companion, daemon_client, truth_clearance

FOREST_MAP = CONFIGS / "maps" / "forest.yaml"
SIH = CONFIGS / "vehicles" / "px4_sih_quadx.yaml"


def _events(proc) -> list[dict]:
    out = []
    for line in proc.err:
        try:
            out.append(json.loads(line))
        except ValueError:
            pass
    return out


def test_a_daemon_goto_found_hovering_near_the_ground_climbs_first(tmp_path):
    # armed, hovering 0.3 m up: the daemon's first goto judges that height on the map's ground.
    # It once had no ground before its first margin fit, judged every armed vehicle airborne and
    # went straight to FLY: from PX4's failsafe descent that met the ground ("ground contact").
    sim = Sim(tmp_path, FOREST_MAP, SIH, [-20, -20, 0.3], lockstep=True, airborne=True)
    d = companion("daemon", "--connect", sim.connect, "--lockstep", "--map", FOREST_MAP, "--vehicle", SIH,
                  "--start", -20, -20, 1, "--control", "tcp://127.0.0.1:0")
    try:
        addr = d.wait_line(lambda x: x.get("event") == "ready", 60)["control"]
        assert daemon_client(addr, "goto", -18, -20, 3)["ok"]
        d.wait_line(lambda x: x.get("event") == "reached", 90)       # the daemon then holds there
    finally:
        d.kill()
        sim.stop()
    ev = _events(d)
    assert not any(e.get("event") == "abort" for e in ev), ev
    target = next(e for e in ev if e.get("event") == "target")
    assert target["climb"] is True and target["target_ned"] == [-20.0, -20.0, -1.0], target
    assert not any(e.get("event") == "start_rejudged" for e in ev)   # judged right at the start
    phases = [e["phase"] for e in ev if e.get("event") == "phase"]
    assert phases.index("climb") < phases.index("fly"), phases
    rows = sim.truth_rows()
    assert min(-float(r["z_ned"]) for r in rows) > 0.05           # never touched the ground
    assert truth_clearance(rows, FOREST_MAP) > 0.0
