"""PNG plots of a flight log: path over the map (top view) and V1 (the rate-level Lyapunov function)."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def write_plots(rec, obstacle_map, out_dir: str) -> list[str]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = [r for r in rec.rows if np.isfinite(r[14])]
    if not rows:
        return []
    a = np.array([r[:20] for r in rows], float)
    t, p = a[:, 0], a[:, 1:4]
    fig, ax = plt.subplots(figsize=(6, 6))
    for pt, r in zip(obstacle_map.to_map_frame(obstacle_map.cyl_point_ned), obstacle_map.cyl_radius):
        ax.add_patch(plt.Circle((pt[0], pt[1]), r, color="0.5"))
    ax.plot(p[:, 0], p[:, 1], "b-", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x ({obstacle_map.frame}), m")
    ax.set_ylabel(f"y ({obstacle_map.frame}), m")
    paths = [str(out / "path.png"), str(out / "lyapunov.png")]
    fig.savefig(paths[0], dpi=100)
    plt.close(fig)
    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax[0].plot(t, a[:, 14])
    ax[0].set_ylabel("V1 (companion's estimate)")
    ax[1].plot(t, a[:, 16:19])
    ax[1].set_ylabel("rate setpoints, rad/s")
    ax[1].set_xlabel("t, s")
    fig.savefig(paths[1], dpi=100)
    plt.close(fig)
    return paths
