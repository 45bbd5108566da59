#!/usr/bin/env python3
"""gamma1 of several runs side by side: the internal length's picture.

Usage: tools/plot_length.py --out PNG [--field gamma1] [--range MIN,MAX] [--time T] ROW ...
  ROW = "LABEL:RUN_DIR,RUN_DIR,..."   one row of panels (e.g. the local law at three spacings),
                                      each panel a run's last frame, titled with its spacing
  --time T                            each panel the run's frame nearest T (s) instead: runs of
                                      different spacings or end times at the same time

Each panel draws the granular particles (those with the field) as points coloured by the field,
one colour range for all panels (default: 0 to the 99th percentile over all of them), so that a
band's width reads the same in every panel. Sector runs are drawn as they are (one sector).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gransph_run  # noqa: E402


def frame_near(run, time_s):
    """Index of the run's frame nearest time_s (the earlier on a tie); -1, the last, for None."""
    if time_s is None:
        return -1
    return int(np.argmin(np.abs(run.frame_times_s - time_s)))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rows", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--field", default="gamma1")
    ap.add_argument("--range", default=None)
    ap.add_argument("--time", type=float, default=None)
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    grid = []
    for r in a.rows:
        label, _, dirs = r.partition(":")
        grid.append((label, [d for d in dirs.split(",") if d]))
    ncol = max(len(d) for _, d in grid)
    frames = {}
    values = []
    for _, dirs in grid:
        for d in dirs:
            run = gransph_run.Run(d)
            f = run.frame(frame_near(run, a.time))
            v = f[a.field]
            ok = np.isfinite(v)
            frames[d] = (run, f.points_m[ok], v[ok], f.time_s)
            values.append(v[ok])
    if a.range:
        lo, hi = (float(x) for x in a.range.split(","))
    else:
        lo, hi = 0.0, float(np.percentile(np.concatenate(values), 99))
    fig, axes = plt.subplots(len(grid), ncol, figsize=(3.2 * ncol + 1.0, 2.8 * len(grid)), squeeze=False,
                             layout="constrained")
    for i, (label, dirs) in enumerate(grid):
        for j in range(ncol):
            ax = axes[i][j]
            ax.set_aspect("equal")
            if j >= len(dirs):
                ax.axis("off")
                continue
            run, x, v, t = frames[dirs[j]]
            dx = float(run.bodies[1]["dx"]) if len(run.bodies) > 1 else float(run.bodies[0]["dx"])
            # A marker one spacing across: the panel is about 2.5 in wide for the larger extent.
            extent = max(np.ptp(x[:, 0]), np.ptp(x[:, 1]))
            size = (72.0 * 2.5 * dx / extent) ** 2 if extent > 0 else 1.0
            sc = ax.scatter(x[:, 0] * 1e3, x[:, 1] * 1e3, c=v, s=size, vmin=lo, vmax=hi, cmap="viridis",
                            linewidths=0)
            ax.set_title(f"{label}\ndx = {dx * 1e6:g} um, t = {t * 1e6:.0f} us", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.set_xlabel("x (mm)", fontsize=7)
            ax.set_ylabel("y (mm)", fontsize=7)
    fig.colorbar(sc, ax=axes, shrink=0.6, label=a.field)
    fig.savefig(a.out, dpi=150)
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
