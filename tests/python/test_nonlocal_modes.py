"""tools/nonlocal_modes.py: the bell average's transform and the critical wavelength.

Run: /usr/bin/python3 -m unittest discover -s tests/python
"""
import importlib.util
import math
import os
import unittest

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_spec = importlib.util.spec_from_file_location("nonlocal_modes", os.path.join(REPO, "tools", "nonlocal_modes.py"))
modes = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(modes)


def transform_by_quadrature(a, n=4001):
    """W(a) from its definition, 6 int_0^1 (1 - s^2)^2 J0(a s) s ds, with J0 by Bessel's integral
    J0(x) = (1/pi) int_0^pi cos(x sin t) dt: no series, no closed form."""
    s = np.linspace(0.0, 1.0, n)
    t = np.linspace(0.0, math.pi, 2001)
    j0 = np.trapz(np.cos(np.outer(a * s, np.sin(t))), t, axis=1) / math.pi
    return 6.0 * np.trapz((1.0 - s**2) ** 2 * j0 * s, s)


class BellTransform(unittest.TestCase):
    def test_matches_its_defining_integral(self):
        # The trapezoid's error in s, h^2/12 (f'(1) - f'(0)) with f'(0) = 6, is 3.1e-8; the bound is 1e-7.
        for a in (0.3, 1.0, 2.0, 4.4, 7.59, 11.0):
            self.assertAlmostEqual(float(modes.bell_transform(a)), transform_by_quadrature(a), delta=1e-7)

    def test_small_argument_is_the_gradient_limit(self):
        a = 1e-2  # W = 1 - a^2/16 + a^4/640 - ...
        self.assertAlmostEqual(float(modes.bell_transform(a)), 1.0 - a**2 / 16 + a**4 / 640, delta=1e-14)

    def test_critical_a_inverts_the_transform(self):
        for ratio in (0.01, 0.25, 0.758, 1.0):
            a = modes.critical_a(ratio)
            self.assertAlmostEqual(1.0 - float(modes.bell_transform(a)), ratio, delta=1e-12)
        # 1 - W peaks at 1.0295 (a = 7.59): above it no wavelength is held.
        self.assertIsNone(modes.critical_a(1.03))
        self.assertIsNotNone(modes.critical_a(1.029))


if __name__ == "__main__":
    unittest.main()
