#!/usr/bin/env python3
"""Coefficients of arc_cosine (simulator/include/ellipsis/geometry/arc_cosine.h).

asin(s) = s + s z P(z), z = s^2, s in [0, 1/2]: P interpolates f(z) = (asin(sqrt z)/sqrt z - 1)/z
at the 12 Chebyshev nodes of [0, 1/4] (degree 11), converted to the power basis. f is summed
from its Taylor series (coefficients (2n)! / (4^n n!^2 (2n + 1))) in long double; the fit
itself is in double, which floors its error at a few ulp of f, and f enters asin multiplied by
s z <= 1/8. Prints each degree's error so the choice can be seen; run: python3 fit_arc_cosine.py
"""
import numpy as np
from numpy.polynomial import Chebyshev, Polynomial

L = np.longdouble


def f(z):
    z = np.asarray(z, dtype=L)
    s = np.zeros_like(z)
    a = L(1)
    term = np.ones_like(z)
    for n in range(1, 60):  # 0.25^59: far below long double's epsilon
        a = a * L(2 * n - 1) / L(2 * n)
        s = s + a / L(2 * n + 1) * term
        term = term * z
    return s


zz = np.linspace(0.0, 0.25, 200001)
exact = f(zz).astype(np.float64)
for deg in range(8, 14):
    nodes = 0.125 + 0.125 * np.cos(np.pi * (np.arange(deg + 1) + 0.5) / (deg + 1))
    p = Chebyshev.fit(nodes, f(nodes).astype(np.float64), deg, domain=[0, 0.25]).convert(
        kind=Polynomial)
    v = np.zeros_like(zz)
    for c in p.coef[::-1]:
        v = v * zz + c
    err = np.abs(v - exact)
    print("degree %d: max |P - f| %.2e, in asin %.2e" % (deg, err.max(), (err * zz * np.sqrt(zz)).max()))
    if deg == 11:
        print("  " + ", ".join(float(c).hex() for c in p.coef))
