#!/usr/bin/env python3
"""Coefficients of the polynomial in include/biped7/core/atan2_pair.hpp.

atan(t) = t + t z P(z) with z = t^2 on |t| <= 1/2. P is the Chebyshev fit of
(atan(sqrt z)/sqrt z - 1)/z on [0, 1/4] (mpmath.chebyfit, 50 digits). Since
|t z P(z)| <= 0.08 |t|, P's own error counts at most 1/4 in the relative error of atan;
the script prints that bound, which must stay far below one unit in the last place (1.1e-16).

Run: python3 tools/atan_coefficients.py
"""
import mpmath as mp

mp.mp.dps = 50
DEGREE = 11  # twelve coefficients: the error of atan is ~2e-17 relative, 1/6 of an ulp


def f(z):
    if z == 0:
        return mp.mpf(-1) / 3
    t = mp.sqrt(z)
    return (mp.atan(t) / t - 1) / z


z_max = mp.mpf(1) / 4
poly, err = mp.chebyfit(f, [0, z_max], DEGREE + 1, error=True)
print(f"// max |P - f| = {mp.nstr(err, 3)}; relative error added to atan <= {mp.nstr(err * z_max, 3)}")
for i, c in enumerate(reversed(poly)):  # lowest degree first
    print(f"{float(c)!r},")
