#!/usr/bin/env python3
"""Plot a material-point CSV written by `gransph point CASE`.

Usage: tools/plot_point.py POINT.csv [OUT_PREFIX] [--case POINT_CASE.toml | --material MATERIAL.toml]
                           [--at T_US,...] [--dpi N]

Writes OUT_PREFIX_stress.png (stress components against time), OUT_PREFIX_path.png (the
p-bar / tau-bar path) and, when the law has internal variables, OUT_PREFIX_state.png.
OUT_PREFIX defaults to the CSV's path without its extension.

With the point case (whose [material] names the material file) or the material file of an
`anand_gu` law, the path plot also draws the law's yield surfaces in p-bar / tau-bar space at the
state of the last row (or of the rows nearest the times --at, in us): the distortion surface
(eqs. 4-7) at the row's eta, mu and Lode parameter, and the consolidation cap (eqs. 22-23) at its
eta. Equations, tables and sections are those of Gailly & Espinosa, Acta Mater. 49 (2001)
4135-4147; their reading is cases/materials/README.md's.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gransph_run  # noqa: E402

# The point CSV's columns and units (cases/README.md "Material-point cases"; energy is specific).
POINT_UNITS = {"time": "s", "sxx": "Pa", "syy": "Pa", "szz": "Pa", "sxy": "Pa", "pressure": "Pa",
               "tau_bar": "Pa", "density": "kg_per_m3", "energy": "J_per_kg", "phi1": "Pa", "phi2": "Pa"}
# State panels: label, unit, scale to the unit.
STATE_AXES = {
    "eta": ("relative density eta", "-", 1.0), "mu": ("friction coefficient mu", "-", 1.0),
    "gamma1": ("gamma1 (distortion)", "-", 1.0), "gamma2": ("gamma2 (consolidation)", "-", 1.0),
    "phi1": ("phi1 (distortion yield fn.)", "MPa", 1e6), "phi2": ("phi2 (cap yield fn.)", "MPa", 1e6),
    "plastic_volume": ("plastic volume ln(eta0/eta)", "-", 1.0),
    "plastic_strain": ("equivalent plastic strain", "-", 1.0), "temperature": ("temperature", "K", 1.0),
}
# The return's active sets (cases/materials/README.md, "Return mapping").
ACTIVE_SETS = ["elastic", "main plane", "edge s1 = s2", "edge s2 = s3", "apex (tension)", "cap",
               "main plane + cap", "edge s1=s2 + cap", "edge s2=s3 + cap", "cap-distortion split"]


# ---- the Anand-Gu surfaces in p-bar / tau-bar space (what the picture needs, nothing more) ----

def cohesion(m, eta):  # eq. 8
    return 0.0 if eta <= m["eta_m"] else m["cohesion_a"] * eta ** m["cohesion_m"] * (eta - m["eta_m"]) / (1 - m["eta_m"])


def cap_pressure(m, eta):  # eq. 23, as printed: unbounded as eta -> 1
    if eta <= m["eta_m"]:
        return 0.0
    return math.inf if eta >= 1 else m["cap_b"] * eta ** m["cap_n"] * (eta - m["eta_m"]) / (1 - eta)


def lode_fraction(sxx, syy, szz, sxy):
    """omega = (s2 - s3)/(s1 - s3) of the principal stresses s1 >= s2 >= s3 (tension positive):
    where the middle one sits; 0.5 in pure shear, 0 or 1 on the triaxial meridians."""
    s = np.linalg.eigvalsh(np.array([[sxx, sxy, 0.0], [sxy, syy, 0.0], [0.0, 0.0, szz]]))[::-1]
    return 0.5 if s[0] - s[2] <= 1e-12 * max(1.0, abs(s[0])) else (s[1] - s[2]) / (s[0] - s[2])


def distortion_surface(m, eta, mu, omega, p_max):
    """phi1 = 0 (eq. 4) as a curve (p-bar, tau-bar), for principal stresses in the proportion
    omega. On the critical plane (eqs. 5-7): tau = R cos(phi), sigma = C - R sin(phi), with R the
    Mohr radius (s1 - s3)/2, C the compressive centre -(s1 + s3)/2 and phi = atan(mu~),
    mu~ = mu sech^2(mu sigma/s*). Walking sigma from the tension limit p0 (eq. 26, s = 0) up,
    tau = s(sigma) gives R and C; then s2 = -C + R (2 omega - 1), so
    p-bar = C - R (2 omega - 1)/3 and tau-bar = sqrt(S:S/2) = R sqrt((2/3)(1 + omega^2 + (1 - omega)^2))."""
    s_star, c = m["s_star"], cohesion(m, eta)
    p0 = -(s_star / mu) * math.atanh(c / s_star)  # eq. 26 (atanh reading)
    sig = p0 + (p_max - p0) * np.linspace(0.0, 1.0, 800) ** 2
    x = mu * sig / s_star
    tau = c + s_star * np.tanh(x)
    phi = np.arctan(mu / np.cosh(x) ** 2)
    R = tau / np.cos(phi)
    C = sig + R * np.sin(phi)
    p = C - R * (2 * omega - 1) / 3
    tb = R * np.sqrt((2.0 / 3.0) * (1 + omega ** 2 + (1 - omega) ** 2))
    return p, tb


def cap_surface(m, eta):
    """phi2 = 0 (eq. 22): sqrt((p - p_c/2)^2 + (tau-bar/M)^2) = p_c/2, the part p-bar >= p_c/2
    where it is active (below it the law takes the cap as inactive)."""
    pc = cap_pressure(m, eta)
    if not math.isfinite(pc) or pc <= 0:
        return None
    th = np.linspace(0.0, math.pi / 2, 200)
    return pc / 2 * (1 + np.cos(th)), m["cap_shape"] * pc / 2 * np.sin(th)


def material_from(args):
    """The anand_gu parameters from --material, or from --case's [material] (file and overrides)."""
    if args.material:
        return gransph_run.read_toml(args.material)
    if args.case:
        case = gransph_run.read_toml(args.case)
        sec = dict(case.get("material", {}))
        m = {}
        if "file" in sec:
            m = gransph_run.read_toml(os.path.join(os.path.dirname(os.path.abspath(args.case)), sec["file"]))
        m.update({k: v for k, v in sec.items() if k not in ("file", "name")})
        m.setdefault("name", sec.get("name", ""))
        return m
    return None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("prefix", nargs="?")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--case")
    g.add_argument("--material")
    ap.add_argument("--at", help="times (us) of the states whose yield surfaces are drawn (default: the last row)")
    ap.add_argument("--dpi", type=int, default=200)
    a = ap.parse_args(argv)
    prefix = a.prefix or os.path.splitext(a.csv)[0]
    d = gransph_run.read_csv(a.csv, units=POINT_UNITS)
    mat = material_from(a)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"font.size": 9, "axes.labelsize": 9, "legend.fontsize": 8})

    t = d["time_s"] * 1e6
    fig, ax = plt.subplots(figsize=(6.5, 4.0), layout="constrained")
    # szz first, wide and light; sxx over it dashed and dark: in uniaxial strain along y they are
    # equal and one would hide the other
    ax.plot(t, d["szz_Pa"] / 1e6, "-", color="C2", lw=3.0, alpha=0.45, label="sigma_zz")
    ax.plot(t, d["sxx_Pa"] / 1e6, "--", color="C0", lw=1.3, label="sigma_xx")
    ax.plot(t, d["syy_Pa"] / 1e6, "-", color="C1", lw=1.3, label="sigma_yy")
    ax.plot(t, d["sxy_Pa"] / 1e6, ":", color="C3", lw=1.6, label="sigma_xy")
    ax.set_xlabel("time (μs)")
    ax.set_ylabel("stress (MPa, tension positive)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.savefig(prefix + "_stress.png", dpi=a.dpi)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 4.5), layout="constrained")
    p_mpa, tb_mpa = d["pressure_Pa"] / 1e6, d["tau_bar_Pa"] / 1e6
    ax.plot(p_mpa, tb_mpa, "-", color="k", lw=1.4, label="path")
    ax.plot(p_mpa[-1], tb_mpa[-1], "o", color="k", ms=4)
    if mat is not None and mat.get("model") == "anand_gu" and "eta" in d:
        rows = [d.rows - 1] if not a.at else [int(np.argmin(np.abs(t - float(x)))) for x in a.at.split(",")]
        p_max = 1.15 * max(np.nanmax(d["pressure_Pa"]), 1e6)
        for j, r in enumerate(rows):
            eta, mu = float(d["eta"][r]), float(d["mu"][r])
            om = lode_fraction(d["sxx_Pa"][r], d["syy_Pa"][r], d["szz_Pa"][r], d["sxy_Pa"][r])
            col = f"C{j}"
            ps, ts = distortion_surface(mat, eta, mu, om, p_max)
            ax.plot(ps / 1e6, ts / 1e6, "-", color=col, lw=1.0,
                    label=f"distortion phi1 = 0 (eq. 4) at t = {t[r]:.3g} μs: eta {eta:.3f}, mu {mu:.3f}, "
                          f"omega {om:.2f}")
            cap = cap_surface(mat, eta)
            if cap is not None:
                ax.plot(cap[0] / 1e6, cap[1] / 1e6, "--", color=col, lw=1.0,
                        label=f"cap phi2 = 0 (eqs. 22-23): p_c = {cap_pressure(mat, eta) / 1e6:.4g} MPa")
            ax.plot(p_mpa[r], tb_mpa[r], "o", color=col, ms=5, mfc="none")
        ax.set_xlim(min(0.0, np.nanmin(p_mpa)) - 0.03 * p_max / 1e6, p_max / 1e6)
        ax.set_ylim(0, 1.3 * max(np.nanmax(tb_mpa), 1e-3))
        ax.text(0.01, 0.99, "omega = (s2 - s3)/(s1 - s3) of the state's principal stresses",
                transform=ax.transAxes, va="top", fontsize=7, color="0.3")
    elif mat is None:
        print("plot_point.py: no --case or --material: the yield surfaces are not drawn")
    ax.set_xlabel("p-bar = -tr(sigma)/3 (MPa)")
    ax.set_ylabel("tau-bar = sqrt(S:S/2) (MPa)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, 0.95), fontsize=7, framealpha=0.9)
    fig.savefig(prefix + "_path.png", dpi=a.dpi)
    plt.close(fig)

    fixed = {"time", "sxx", "syy", "szz", "sxy", "pressure", "tau_bar", "density", "energy"}
    state = [n for n in d.raw_names if n not in fixed and d[n].dtype.kind == "f" and np.isfinite(d[n]).any()]
    written = [prefix + "_stress.png", prefix + "_path.png"]
    if state:
        fig, axes = plt.subplots(len(state), 1, figsize=(6.5, 1.45 * len(state) + 0.6), sharex=True,
                                 squeeze=False, layout="constrained")
        for ax, n in zip(axes[:, 0], state):
            label, unit, sc = STATE_AXES.get(n, (n, "-", 1.0))
            y = d[n] / sc
            if n == "active_set":
                # categorical: a step plot whose ticks name the sets the path visited
                ax.step(t, y, where="post", color="C0")
                seen = sorted({int(v) for v in y[np.isfinite(y)]})
                ax.set_yticks(seen, [f"{k} {ACTIVE_SETS[k] if k < len(ACTIVE_SETS) else ''}" for k in seen],
                              fontsize=7)
                ax.set_ylim(min(seen) - 0.5, max(seen) + 0.5)
                ax.set_ylabel("active set")
            else:
                ax.plot(t, np.where(np.isfinite(y), y, np.nan), color="C0")
                ax.set_ylabel(f"{label}\n({unit})", fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("time (μs)")
        fig.savefig(prefix + "_state.png", dpi=a.dpi)
        plt.close(fig)
        written.append(prefix + "_state.png")
    print("wrote " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
