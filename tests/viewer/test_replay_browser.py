"""The replay pages in headless Chromium: no JS error, a canvas that is not blank, and a slider that
moves the vehicle marker to where the log says the vehicle was."""
from __future__ import annotations

import csv

import numpy as np

from browser import pixel_stats, png_array

READY_MS = 90_000


def _last_row(path) -> np.ndarray:
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return np.array([float(rows[-1][k]) for k in ("px", "py", "pz")]), np.array(
        [float(rows[0][k]) for k in ("px", "py", "pz")])


def _open(page, html) -> None:
    page.goto(html.resolve().as_uri())
    page.wait_for_selector("body[data-ready='1']", timeout=READY_MS)
    outside = [u for u in page.requests if not u.startswith(("file:", "data:", "blob:"))]
    assert outside == [], f"the page must work offline; it requested {outside}"


def _check_not_blank(page) -> bytes:
    png = page.locator("#scene3d").screenshot()
    s = pixel_stats(png)
    # a blank WebGL canvas is one colour; the scene has obstacles, axes, a coloured path
    assert s["non_background"] > 0.03 and s["colours"] > 50 and s["std"] > 10, s
    panels = pixel_stats(page.locator("#panels").screenshot())
    assert panels["non_background"] > 0.02 and panels["colours"] > 10, panels
    return png


def _marker(page):
    return np.array(page.evaluate("window.replay.marker()"), float)


def _slide_to_end_and_check(page, last, first) -> None:
    before = _marker(page)
    np.testing.assert_allclose(before, first, atol=2e-3)        # the slider starts at the first row
    shot0 = page.locator("#scene3d").screenshot()
    page.focus("#slider")
    page.keyboard.press("End")
    page.wait_for_function("(p) => { const m = window.replay.marker();"
                           " return m && Math.hypot(m[0]-p[0], m[1]-p[1], m[2]-p[2]) > 1e-6; }",
                           arg=before.tolist(), timeout=10_000)
    after = _marker(page)
    np.testing.assert_allclose(after, last, atol=2e-3)          # ... and ends where the log ends
    assert np.linalg.norm(after - before) > 1.0
    page.wait_for_timeout(300)        # let WebGL present the frame
    shot1 = page.locator("#scene3d").screenshot()
    a, b = png_array(shot0), png_array(shot1)
    assert a.shape == b.shape and (np.abs(a - b).sum(axis=2) > 30).mean() > 1e-4, "the scene did not change"
    page.keyboard.press("Home")
    page.wait_for_function("(p) => { const m = window.replay.marker();"
                           " return m && Math.hypot(m[0]-p[0], m[1]-p[1], m[2]-p[2]) < 1e-2; }",
                           arg=first.tolist(), timeout=10_000)
    assert page.input_value("#slider") == "0"


def _check_colour_toggle(page) -> None:
    title = "() => document.getElementById('scene3d').data[window.replay.traces.path].line.colorbar.title.text"
    assert "speed" in page.evaluate(title)
    page.check("input[value=clearance]")
    page.wait_for_function(f"() => ({title})().includes('clearance')", timeout=10_000)


def test_quickstart_replay_in_chromium(quickstart, chromium_page):
    page = chromium_page
    _open(page, quickstart["replay"])                     # written by `fly --plot DIR`
    assert page.errors == []
    title = page.inner_text("#title")
    assert "forest" in title and "paper_quadrotor" in title and "reached in" in title, title
    _check_not_blank(page)
    last, first = _last_row(quickstart["log"])
    _slide_to_end_and_check(page, last, first)
    _check_colour_toggle(page)
    # linked panels: distance, clearance, V1, rates, thrust, phase/mode (a fly log has them all)
    panels = page.evaluate("window.replay.meta && Array.from(document.querySelectorAll('#panels .annotation-text'))"
                           ".map(e => e.textContent)")
    for want in ("distance to goal", "clearance", "Lyapunov", "rate setpoints", "thrust", "phase / mode"):
        assert any(want in p for p in panels), (want, panels)
    assert page.errors == []


def test_debris_replay_in_chromium(debris, chromium_page):
    page = chromium_page
    _open(page, debris["replay"])                         # written by `reproduce --out DIR`
    assert page.errors == []
    title = page.inner_text("#title")
    assert "debris" in title and "nanosat" in title and "reached in" in title, title
    _check_not_blank(page)
    last, first = _last_row(debris["log"])
    _slide_to_end_and_check(page, last, first)
    panels = page.evaluate("Array.from(document.querySelectorAll('#panels .annotation-text')).map(e => e.textContent)")
    assert not any("phase / mode" in p or "rate setpoints" in p for p in panels), panels   # not in the CSV
    # play (20x): the marker moves by itself, from the first row
    page.select_option("#speedup", "20")
    page.click("#play")
    page.wait_for_function("(p) => { const m = window.replay.marker();"
                           " return m && Math.hypot(m[0]-p[0], m[1]-p[1], m[2]-p[2]) > 0.05; }",
                           arg=first.tolist(), timeout=30_000)
    page.click("#play")
    assert page.errors == []


def test_sensed_map_replay_in_chromium(sensed, chromium_page):
    """fly --sense --log writes LOG.sensed.npz; the replay draws the voxels and boxes of the
    update at the cursor: little or nothing at the start, the sensed forest at the end."""
    import numpy as np
    rec = np.load(sensed["record"])
    assert len(rec["t_mission"]) > 50 and len(rec["box_update"]) > 0
    page = chromium_page
    _open(page, sensed["replay"])
    assert page.errors == []
    count = ("() => { const d = document.getElementById('scene3d').data, T = window.replay.traces;"
             " return [d[T.sensedVox].x.length, d[T.sensedBox].x.length]; }")
    page.focus("#slider")
    page.keyboard.press("End")
    # the planar sensor's map is one layer (docs/SENSING.md): ~10 voxels near the goal, 0 at the start
    page.wait_for_function(f"() => ({count})()[0] > 5", timeout=10_000)
    vox_end, box_end = page.evaluate(count)
    # the update the replay shows at the end: the last of those it carries (payload's pick) whose
    # time is at or before the log's last row (an update can come after the last logged tick)
    from offboard.viewer.payload import SENSED_UPDATES_MAX
    with open(sensed["log"], newline="") as fh:
        t_end = float(list(csv.DictReader(fh))[-1]["t"])
    tm = rec["t_mission"]
    carried = np.unique(np.linspace(0, len(tm) - 1, min(len(tm), SENSED_UPDATES_MAX)).round().astype(int))
    shown = [int(u) for u in carried if round(float(tm[u]), 3) <= t_end]
    last = shown[-1] if shown else int(carried[0])
    sel = rec["box_update"] == last
    n_round = int((rec["box_radius"][sel] > 0).sum())          # an upright capsule: 2 rims of 17
    n_boxes = int(sel.sum()) - n_round                         # points and 4 uprights, each with a gap;
    assert n_boxes + n_round > 0                               # a box: 12 edges of 2 points and a gap
    assert box_end == 36 * n_boxes + 48 * n_round, (box_end, n_boxes, n_round)
    page.keyboard.press("Home")
    page.wait_for_function(f"(n) => ({count})()[0] < n", arg=vox_end, timeout=10_000)
    assert page.errors == []
