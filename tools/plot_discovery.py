#!/usr/bin/env python3
"""Plot a discrepancy report written by `gransph discover`.

Usage: tools/plot_discovery.py REPORT_DIR

Writes REPORT_DIR/overlay.png: per channel, the data with its sigma, the starting model (every
candidate effect off) and the final model (the effects added), and below each the whitened
residuals (y - model)/sigma of both; REPORT_DIR/misfit.png: chi2/dof per iteration.
"""
import csv
import json
import os
import sys

import numpy as np


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = {}
    with open(os.path.join(d, "overlay.csv")) as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["channel"], []).append([float(r[k]) for k in ("t", "y", "sigma", "model_initial", "model_final")])
    report = json.load(open(os.path.join(d, "report.json")))
    names = list(rows)
    fig, axes = plt.subplots(2, len(names), figsize=(4.8 * len(names), 6.5), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.4]})
    for k, ch in enumerate(names):
        a = np.array(rows[ch])
        t = a[:, 0] * 1e6
        ax, ar = axes[0][k], axes[1][k]
        ax.errorbar(t, a[:, 1], yerr=a[:, 2], fmt=".", ms=3, color="0.3", label="data")
        ax.plot(t, a[:, 3], "C3--", label="start (effects off)")
        ax.plot(t, a[:, 4], "C0-", label="final: " + (", ".join(report["added"]) or "nothing added"))
        ax.set_title(ch)
        ax.legend(fontsize=7)
        ar.plot(t, (a[:, 1] - a[:, 3]) / a[:, 2], "C3.", ms=3)
        ar.plot(t, (a[:, 1] - a[:, 4]) / a[:, 2], "C0.", ms=3)
        ar.axhline(0, color="0.5", lw=0.5)
        ar.set_xlabel("t (us)")
        ar.set_ylabel("(y - model)/sigma")
        ar.set_yscale("symlog", linthresh=3)
    fig.suptitle(f"{os.path.basename(report['experiment'])}: outcome {report['outcome']}")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "overlay.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(5, 3.5))
    vals = [it["detection"]["chi2_per_dof"] for it in report["iterations"]] + [report["final_detection"]["chi2_per_dof"]]
    labels = [f"start {i + 1}" for i in range(len(report["iterations"]))] + ["final"]
    ax.semilogy(range(len(vals)), vals, "o-")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xticks(range(len(vals)), labels, fontsize=8)
    ax.set_ylabel("chi2 / dof")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "misfit.png"), dpi=120)
    print(os.path.join(d, "overlay.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
