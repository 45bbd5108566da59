#!/usr/bin/python3
"""Which wavelengths the internal length holds open (cases/materials/README.md, "Internal length").

A perturbation of gamma1 of wavenumber k gains the strength g (1 - W(kR)), W(a) = 48 J3(a)/a^3
the bell average's transform, so in a layer softening at H = d tau/d gamma1 < 0 it grows only where
H + g (1 - W(kR)) < 0. This prints, for each H, the regime and the critical wavelength
2 pi R / a_c (1 - W(a_c) = |H|/g): waves shorter than it are stable.

  tools/nonlocal_modes.py --R 200e-6 --g 1e8 --H -4e6 --H -2e7
  tools/nonlocal_modes.py --R 200e-6 --g 1e8 --point out.csv   # H from a `gransph point` CSV:
      the secant from the peak shear stress to the end, and the steepest slope over 0.02 of gamma1
"""
import argparse
import math

import numpy as np


def bell_transform(a):
    """W(a) = 48 J3(a)/a^3 by J3's series (numpy has no Bessel J; exact to ~1e-9 for a < 12)."""
    a = np.asarray(a, dtype=float)
    half = a / 2.0
    j3 = sum((-1) ** m / (math.factorial(m) * math.factorial(m + 3)) * half ** (2 * m + 3) for m in range(40))
    return 48.0 * j3 / a**3


GRID = np.linspace(1e-3, 12.0, 120001)  # a, through the maximum of 1 - W (a = 7.59)
ONE_MINUS_W = 1.0 - bell_transform(GRID)
MAX_ONE_MINUS_W = float(ONE_MINUS_W.max())


def critical_a(ratio):
    """The root a_c of 1 - W(a) = ratio on the rising branch (None where ratio >= max(1 - W))."""
    a, one_minus = GRID, ONE_MINUS_W
    top = int(np.argmax(one_minus))
    if ratio >= one_minus[top]:
        return None
    i = int(np.argmax(one_minus[: top + 1] >= ratio))
    lo, hi = a[i - 1], a[i]  # refine by bisection
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if 1.0 - bell_transform(mid) >= ratio:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def slopes_from_point(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    g1, tau = d["gamma1"], np.abs(d["sxy"])
    peak = int(np.argmax(tau))
    secant = (tau[-1] - tau[peak]) / (g1[-1] - g1[peak]) if g1[-1] > g1[peak] else float("nan")
    steepest = 0.0
    for i in range(peak, len(g1)):
        j = int(np.searchsorted(g1, g1[i] + 0.02))
        if j < len(g1):
            steepest = min(steepest, (tau[j] - tau[i]) / (g1[j] - g1[i]))
    print(f"{path}: peak {tau[peak] / 1e6:.2f} MPa at gamma1 {g1[peak]:.3f}, {tau[-1] / 1e6:.2f} MPa at {g1[-1]:.3f}")
    return [("secant, peak to end", secant), ("steepest over 0.02", steepest)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--R", type=float, required=True, help="nonlocal_length (m)")
    ap.add_argument("--g", type=float, required=True, help="gradient_modulus (Pa)")
    ap.add_argument("--H", type=float, action="append", default=[], help="softening slope d tau/d gamma1 (Pa)")
    ap.add_argument("--point", help="a gransph point CSV to take H from")
    args = ap.parse_args()
    if not (args.R > 0 and args.g > 0):
        ap.error("--R and --g must be positive")
    cases = [("given", h) for h in args.H]
    if args.point:
        cases += slopes_from_point(args.point)
    if not cases:
        ap.error("give --H or --point")
    for label, h in cases:
        if not (h < 0):
            print(f"{label}: H = {h / 1e6:.3g} MPa, no softening: no mode grows from the material alone")
            continue
        ratio = -h / args.g
        a = critical_a(ratio)
        if a is None:
            print(f"{label}: H = {h / 1e6:.3g} MPa, |H|/g = {ratio:.3g} >= {MAX_ONE_MINUS_W:.4f}: every short wave grows "
                  "(the band's width is the discretisation's)")
            continue
        lam = 2.0 * math.pi * args.R / a
        print(f"{label}: H = {h / 1e6:.3g} MPa, |H|/g = {ratio:.3g}, a_c = {a:.3f}: critical wavelength "
              f"{lam * 1e6:.0f} um (half {lam * 5e5:.0f} um); shorter waves are stable")


if __name__ == "__main__":
    main()
