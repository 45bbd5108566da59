#!/usr/bin/env python3
"""Plot a discrepancy report written by `gransph discover`.

Usage: tools/plot_discovery.py REPORT_DIR [--experiment EXP.toml]

Writes REPORT_DIR/overlay.png: per channel, the data with its sigma, the starting model (every
candidate effect off) and the final model (the effects added, named with their fitted
parameters), and below each the whitened residuals (y - model)/sigma of both;
REPORT_DIR/misfit.png: chi2/dof per iteration, each step labelled with the effect it added.
Channel units come from the experiment's channels (their `quantity`: a stress component in Pa,
eta dimensionless, a probe velocity in m/s); the experiment file is report.json's, or
--experiment when that path does not resolve from here.
"""
import argparse
import csv
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gransph_run  # noqa: E402

# quantity (or channel name) -> (unit in SI, display scale, display unit)
QUANTITY_UNITS = {
    "sxx": ("Pa", 1e6, "MPa"), "syy": ("Pa", 1e6, "MPa"), "szz": ("Pa", 1e6, "MPa"), "sxy": ("Pa", 1e6, "MPa"),
    "pressure": ("Pa", 1e6, "MPa"), "tau_bar": ("Pa", 1e6, "MPa"),
    "normal_stress": ("Pa", 1e6, "MPa"), "shear_stress": ("Pa", 1e6, "MPa"),
    "normal_velocity": ("m/s", 1.0, "m/s"), "shear_velocity": ("m/s", 1.0, "m/s"),
    "eta": ("-", 1.0, "-"), "relative_density": ("-", 1.0, "-"), "density": ("kg/m^3", 1.0, "kg/m^3"),
}
# the candidate effects' parameters with a unit (the others are dimensionless)
PARAMETER_UNITS = {"relaxation_time": "s", "cohesion_a": "Pa", "cap_b": "Pa", "s_star": "Pa",
                   "dense_youngs_modulus": "Pa"}


def channel_units(report, experiment):
    """{channel: (scale, display unit)} from the experiment's channels, else by channel name."""
    path = experiment or report.get("experiment", "")
    out = {}
    if path and os.path.exists(path):
        for ch in gransph_run.read_toml(path).get("channels", []):
            q = ch.get("quantity", ch.get("name"))
            if q in QUANTITY_UNITS:
                out[ch["name"]] = QUANTITY_UNITS[q][1:]
    return out


def added_text(report):
    """'rate_dependence (relaxation_time = 1.0e-10 s)' per effect added, in order."""
    out = []
    for it in report["iterations"]:
        eff = it.get("added")
        if not eff:
            continue
        pars = []
        for t in it.get("tried", []):
            if t.get("effect") == eff and t.get("accepted"):
                for p in t.get("fit", {}).get("parameters", []):
                    u = PARAMETER_UNITS.get(p["name"], "")
                    pars.append(f"{p['name']} = {p['value']:.3g}{' ' + u if u else ''}")
        out.append(eff + (f"\n  ({', '.join(pars)})" if pars else ""))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("report_dir")
    ap.add_argument("--experiment")
    a = ap.parse_args(argv)
    d = a.report_dir
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter, NullLocator, SymmetricalLogLocator
    plt.rcParams.update({"font.size": 9, "axes.labelsize": 9, "legend.fontsize": 7})

    rows = {}
    with open(os.path.join(d, "overlay.csv")) as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["channel"], []).append([float(r[k]) for k in ("t", "y", "sigma", "model_initial", "model_final")])
    with open(os.path.join(d, "report.json")) as f:
        report = json.load(f)
    units = channel_units(report, a.experiment)
    added = added_text(report)
    final_label = "final: + " + "\n+ ".join(added) if added else "final: nothing added"
    names = list(rows)
    fig, axes = plt.subplots(2, len(names), figsize=(max(3.3 * len(names), 6.5), 5.8), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.4]}, layout="constrained", sharex="col")
    for k, ch in enumerate(names):
        arr = np.array(rows[ch])
        t = arr[:, 0] * 1e6
        scale, unit = units.get(ch, QUANTITY_UNITS.get(ch, ("", 1.0, "SI units"))[1:])
        ax, ar = axes[0][k], axes[1][k]
        ax.errorbar(t, arr[:, 1] / scale, yerr=arr[:, 2] / scale, fmt=".", ms=3, color="0.3", label="data +- sigma")
        ax.plot(t, arr[:, 3] / scale, "C3--", label="start (effects off)")
        ax.plot(t, arr[:, 4] / scale, "C0-", label=final_label)
        ax.set_title(ch.replace("_", " "))
        ax.set_ylabel(f"{ch.replace('_', ' ')} ({unit})")
        ax.grid(alpha=0.3)
        ar.plot(t, (arr[:, 1] - arr[:, 3]) / arr[:, 2], "C3.", ms=3)
        ar.plot(t, (arr[:, 1] - arr[:, 4]) / arr[:, 2], "C0.", ms=3)
        ar.axhline(0, color="0.5", lw=0.5)
        ar.set_xlabel("time (μs)")
        ar.set_ylabel("(y - model)/sigma (-)")
        ar.set_yscale("symlog", linthresh=3)
        ar.yaxis.set_major_locator(SymmetricalLogLocator(linthresh=3, base=10, subs=[1.0, 3.0]))
        ar.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ar.yaxis.set_minor_locator(NullLocator())
        ar.grid(alpha=0.3)
    axes[0][-1].legend(loc="lower right")
    fig.suptitle(f"{os.path.basename(report['experiment'])}: outcome {report['outcome']}; "
                 f"added: {', '.join(report['added']) or 'nothing'}")
    fig.savefig(os.path.join(d, "overlay.png"), dpi=200)
    plt.close(fig)

    # chi2/dof before each iteration's addition and after the last: the step from point i to
    # point i + 1 is what iteration i added
    its = report["iterations"]
    vals = [it["detection"]["chi2_per_dof"] for it in its] + [report["final_detection"]["chi2_per_dof"]]
    labels, have = [], []
    for i, it in enumerate(its):
        labels.append("start: effects off" if not have else "with " + ", ".join(have))
        if it.get("added"):
            have.append(it["added"])
    labels.append("final: " + (", ".join(have) if have else "nothing added"))
    fig, ax = plt.subplots(figsize=(5.5, 3.8), layout="constrained")
    ax.semilogy(range(len(vals)), vals, "o-", color="C0")
    for i, it in enumerate(its):
        if it.get("added"):
            ax.annotate(f"+ {it['added']}", xy=(i + 0.5, np.sqrt(vals[i] * vals[i + 1])), ha="left", va="center",
                        fontsize=8, color="C3", xytext=(4, 0), textcoords="offset points")
    ax.axhline(1.0, color="0.5", lw=0.8, label="chi2/dof = 1 (the data's noise)")
    ax.set_xticks(range(len(vals)), labels, fontsize=7, rotation=15, ha="right")
    ax.set_ylabel("chi2 / dof (-)")
    ax.set_xlabel("model at each iteration of the discovery")
    ax.set_title(f"{os.path.basename(report['experiment'])}: added {', '.join(report['added']) or 'nothing'}")
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3, which="both")
    fig.savefig(os.path.join(d, "misfit.png"), dpi=200)
    plt.close(fig)
    print(os.path.join(d, "overlay.png"))
    print(os.path.join(d, "misfit.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
