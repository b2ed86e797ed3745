"""Figures like the paper's: Fig. 1 (3D trajectory among the obstacles, and a top view) and
Figs. 2-3 (position, velocity, torques, thrust, V and its derivative against time)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _obstacles_map_frame(m):
    """Cylinders (point, axis, radius) and spheres (centre, radius) in the map's frame."""
    cyl = [(m.to_map_frame(o), m.to_map_frame(a), r)
           for o, a, r in zip(m.cyl_point_ned, m.cyl_axis_ned, m.cyl_radius)]
    sph = [(m.to_map_frame(c), r) for c, r in zip(m.sph_center_ned, m.sph_radius)]
    return cyl, sph


def _draw_prims(m, ax, ax2):
    """Each primitive by its module's `plot` (offboard/primitives: boxes as a wireframe and a
    footprint, capsules as thick segments, ellipsoids as surfaces); what is not drawn (planes) is
    counted, and named in the title."""
    from .primitives.registry import by_kind
    pr = getattr(m, "prims", None)
    if pr is None:
        return 0
    n_planes = 0
    for k, c, A, h, r in zip(pr.kind, pr.center, pr.axes, pr.half, pr.radius):
        p = by_kind(int(k))
        if p.plot is None or not p.plot(m, ax, ax2, c, A, h, r):
            n_planes += 1
    return n_planes


def outcome_title(scene: str, vehicle: str, summary: dict) -> str:
    """`scene · vehicle · outcome · min clearance`, as in the replay page's title."""
    if summary.get("reached") and summary.get("time_to_goal") is not None:
        outcome = f"reached in {summary['time_to_goal']:.1f} s"
    else:
        outcome = f"not reached ({summary['failure']})" if summary.get("failure") else "not reached"
    parts = [scene, vehicle, outcome]
    if summary.get("min_clearance") is not None:
        parts.append(f"min clearance {summary['min_clearance']:.2f} m")
    return " · ".join(parts)


def trajectory_figure(path, m, p_map, start, goal, title: str, p_reached=None, p_least=None) -> None:
    """3D view and top view of the path among the obstacles (map frame); the goal-reached point
    and the point of least clearance marked when given."""
    cyl, sph = _obstacles_map_frame(m)
    fig = plt.figure(figsize=(13, 6))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    pad = 2.0 if not len(getattr(m, "prims", ())) else 9.0     # show the buildings beside the path
    lo = np.minimum(p_map.min(0), np.minimum(start, goal)) - pad
    hi = np.maximum(p_map.max(0), np.maximum(start, goal)) + pad
    zlo, zhi = (min(lo[2], 0.0), hi[2] + 3.0) if pad == 2.0 else (0.0, p_map[:, 2].max() + 8.0)
    uu, vv = np.mgrid[0:2 * np.pi:16j, 0:np.pi:9j]
    for o, a, r in cyl:
        tt = np.linspace(-30, 30, 2)
        # draw the part of the infinite cylinder inside the view box (axis roughly vertical)
        th = np.linspace(0, 2 * np.pi, 16)
        n1 = np.cross(a, [1.0, 0, 0] if abs(a[0]) < 0.9 else [0, 1.0, 0])
        n1 /= np.linalg.norm(n1)
        n2 = np.cross(a, n1)
        s = (np.array([zlo, zhi]) - o[2]) / a[2] if abs(a[2]) > 1e-6 else tt
        ring = o + r * (np.outer(np.cos(th), n1) + np.outer(np.sin(th), n2))
        X = np.stack([ring[:, 0] + s[0] * a[0], ring[:, 0] + s[1] * a[0]])
        Y = np.stack([ring[:, 1] + s[0] * a[1], ring[:, 1] + s[1] * a[1]])
        Zs = np.stack([ring[:, 2] + s[0] * a[2], ring[:, 2] + s[1] * a[2]])
        ax.plot_surface(X, Y, Zs, color="saddlebrown", alpha=0.6, linewidth=0)
    for c, r in sph:
        ax.plot_surface(c[0] + r * np.cos(uu) * np.sin(vv), c[1] + r * np.sin(uu) * np.sin(vv),
                        c[2] + r * np.cos(vv), color="forestgreen" if cyl else "gray",
                        alpha=0.35, linewidth=0)
    ax.plot(*p_map.T, color="tab:blue", lw=2, label="trajectory")
    ax.scatter(*start, color="k", marker="o", s=30, label="start")
    ax.scatter(*goal, color="r", marker="*", s=120, label="goal")
    if p_reached is not None:
        ax.scatter(*p_reached, facecolors="none", edgecolors="green", s=110, linewidths=2, label="goal reached")
    if p_least is not None:
        ax.scatter(*p_least, color="darkorange", marker="x", s=60, label="least clearance")
    ax.set_xlim(lo[0], hi[0]), ax.set_ylim(lo[1], hi[1]), ax.set_zlim(zlo, zhi)
    ax.set_xlabel(f"x ({m.frame}) [m]"), ax.set_ylabel("y [m]"), ax.set_zlabel("z [m]")
    ax.set_title("3D view"), ax.legend(loc="upper left", fontsize=8)
    ax2 = fig.add_subplot(1, 2, 2)
    for o, a, r in cyl:
        ax2.add_patch(plt.Circle((o[0], o[1]), r, color="saddlebrown"))
    for c, r in sph:
        ax2.add_patch(plt.Circle((c[0], c[1]), r, fill=False, ls="--",
                                 color="forestgreen" if cyl else "gray"))
    n_planes = _draw_prims(m, ax, ax2)
    if getattr(m, "ground_z_ned", None) is not None or n_planes:
        title = f"{title} (ground{f' + {n_planes} half-spaces' if n_planes else ''} not drawn)"
    ax2.plot(p_map[:, 0], p_map[:, 1], color="tab:blue", lw=2)
    ax2.plot(*start[:2], "ko"), ax2.plot(*goal[:2], "r*", ms=14)
    if p_reached is not None:
        ax2.plot(*p_reached[:2], "o", mfc="none", mec="green", mew=2, ms=13)
    if p_least is not None:
        ax2.plot(*p_least[:2], "x", color="darkorange", mew=2, ms=9)
    ax2.set_aspect("equal"), ax2.set_xlim(lo[0], hi[0]), ax2.set_ylim(lo[1], hi[1])
    ax2.set_xlabel("x [m]"), ax2.set_ylabel("y [m]"), ax2.grid(alpha=0.3)
    ax2.set_title("top view (trunks solid, canopies dashed)" if cyl else "top view")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(Path(path), dpi=90)
    plt.close(fig)


def states_figure(path, t, p_map, v_map, tau, u, V, Vdot, title: str, vname: str = "V2",
                  t_reached: float | None = None) -> None:
    """Position, velocity, torques, thrust, V and dV/dt against time (goal-reached instant marked)."""
    fig, axs = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    panels = [(p_map, "position [m]", ["x", "y", "z"]), (v_map, "velocity [m/s]", ["vx", "vy", "vz"]),
              (tau, "torque [N m] (body FRD)", ["tau_x", "tau_y", "tau_z"]), (u[:, None], "thrust u [N]", ["u"]),
              (V[:, None], vname, [vname]), (Vdot[:, None], f"d{vname}/dt (predicted)", [f"{vname}dot"])]
    for ax, (y, label, names) in zip(axs.flat, panels):
        for k in range(y.shape[1]):
            ax.plot(t, y[:, k], label=names[k])
        ax.set_ylabel(label), ax.grid(alpha=0.3)
        if y.shape[1] > 1:
            ax.legend(loc="best", fontsize=8)
        if t_reached is not None:
            ax.axvline(t_reached, color="green", ls="--", lw=1.2)
    if t_reached is not None:
        axs[0, 0].annotate(f"goal reached {t_reached:.1f} s", (t_reached, 1.0), xycoords=("data", "axes fraction"),
                           ha="right", va="bottom", fontsize=8, color="green")
    axs[-1, 0].set_xlabel("t [s]"), axs[-1, 1].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(Path(path), dpi=90)
    plt.close(fig)
