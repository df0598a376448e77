"""The analytic fit of the cloth environment albedo (``env: fit``), fitted to the exact E(NoV, alpha).

    python -m tools.cloth_fit

prints the coefficients that ``models/cloth/cloth.hlsl`` (``CL_ClothEnvironmentAlbedo``, env: fit) and
``customlit.models.cloth.dfg.FIT_COEFFS`` hold, with the fit's error.

The form, per visibility: ``E ~ exp(a(y) NoV + b(y)) + c(y) + d(y) NoV`` with ``y = ln(p / 0.045) /
ln(1 / 0.045)`` (log perceptual roughness, as the table's y) and a, b, c, d polynomials in y (cubic for
Ashikhmin, quartic for Charlie). The exponential carries the grazing peak of smooth cloth (width ~ p
in NoV), the linear part the slow fall-off of rough cloth. What the shader uses is ``saturate`` of it,
so the fit only has to stay above 1 where E does.

Fitting: E on a 129 x 129 grid (NoV = x^2 (1 + p) ... as the table's sqrt mapping, so the grazing end
is dense) by ``reference.cloth.albedo_quadrature``; for each roughness row the best (a, b, c, d) in the
max norm (a by grid search, the rest by linear least squares), polynomials through those rows, then
Gauss-Newton on all coefficients with weights that grow with the residual (toward the minimax fit).
Deterministic: no random numbers.
"""

from __future__ import annotations

import numpy as np

from customlit.models.cloth.dfg import FIT_DEGREE, MIN_P, fit_albedo
from customlit.reference import cloth as rc

GRID = 129
QUAD_U, QUAD_PHI = 96, 48


def fit_grid() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(NoV, p, y) on the fitting grid, [row = roughness, column = NoV]."""
    x = np.linspace(0.0, 1.0, GRID)
    y = np.linspace(0.0, 1.0, GRID)
    p = MIN_P * (1.0 / MIN_P) ** y
    x2 = x * x
    nov = np.maximum(x2[None, :] * p[:, None] / (1.0 + p[:, None] - x2[None, :]), rc.MIN_NOV)
    return nov, np.broadcast_to(p[:, None], nov.shape), np.broadcast_to(y[:, None], nov.shape)


def _row_fit(e: np.ndarray, v: np.ndarray) -> tuple[float, ...]:
    """Best (error, a, B, c) of ``B exp(a NoV) + c`` for one roughness row, in the max norm."""
    below = e < 1.0
    best = None
    for a in -np.geomspace(0.05, 400.0, 2000):
        A = np.stack([np.exp(a * v[below]), np.ones(below.sum())], axis=1)
        coef = np.linalg.lstsq(A, e[below], rcond=None)[0]
        f = np.exp(a * v) * coef[0] + coef[1]
        err = float(np.max(np.abs(np.clip(f, 0.0, 1.0) - np.clip(e, 0.0, 1.0))))
        if best is None or err < best[0]:
            best = (err, a, max(coef[0], 1e-6), coef[1])
    return best


def _gauss_newton(resid, th: np.ndarray, iterations: int, step: float) -> tuple[np.ndarray, float]:
    """Gauss-Newton with residual-growing weights (toward the minimax fit); the best iterate."""
    best = (float(np.abs(resid(th)).max()), th.copy())
    for _ in range(iterations):
        r = resid(th)
        J = np.stack([(resid(th + 1e-6 * e) - r) / 1e-6 for e in np.eye(th.size)], axis=1)
        w = 1.0 + 20.0 * (np.abs(r) / (np.abs(r).max() + 1e-12)) ** 2
        th = th + step * np.linalg.lstsq(J * w[:, None], -r * w, rcond=None)[0]
        m = float(np.abs(resid(th)).max())
        if m < best[0]:
            best = (m, th.copy())
    return best[1], best[0]


def fit(visibility: str, E: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """(coefficients as 4 rows of polynomial coefficients, highest power first; max error on the grid).
    Two stages: without the linear term d (rows, then Gauss-Newton), then with it."""
    nov, p, y = fit_grid()
    if E is None:
        E = rc.albedo_quadrature(nov, p * p, visibility, QUAD_U, QUAD_PHI)
    target = np.clip(E, 0.0, 1.0)
    deg = FIT_DEGREE[visibility]
    k = deg + 1
    rows = np.array([_row_fit(E[j], nov[j]) for j in range(GRID)])
    y1 = y[:, 0]
    th = np.concatenate([np.polyfit(y1, rows[:, 1], deg), np.polyfit(y1, np.log(rows[:, 2]), deg),
                         np.polyfit(y1, rows[:, 3], deg)])

    def resid(t: np.ndarray) -> np.ndarray:
        coeffs = t.reshape(-1, k)
        if coeffs.shape[0] == 3:
            coeffs = np.concatenate([coeffs, np.zeros((1, k))])
        with np.errstate(over="ignore"):
            return (np.clip(fit_albedo(nov, y, coeffs), 0.0, 1.0) - target).ravel()

    th, _ = _gauss_newton(resid, th, 30, 0.7)
    th, err = _gauss_newton(resid, np.concatenate([th, np.zeros(k)]), 60, 0.3)
    return th.reshape(4, k), err


def main() -> None:
    for vis in rc.VISIBILITIES:
        coeffs, err = fit(vis)
        print(f"{vis}: max |saturate(fit) - saturate(E)| on the grid = {err:.4f}")
        for name, row in zip("abcd", coeffs, strict=True):
            print(f"  {name}: ({', '.join(f'{c:.6g}' for c in row)})")


if __name__ == "__main__":
    main()
