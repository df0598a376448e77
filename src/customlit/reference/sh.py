"""Unity / URP L2 spherical harmonics: projection, Unity's 7-float4 packing and ``SampleSH``.

Sources (read, restated here; no code copied):

* Basis and evaluation: Unity core ``ShaderLibrary/SphericalHarmonics.hlsl`` -- ``kSHBasis0..4``,
  ``kSHBasisCoef = {k0, -k1, k1, -k1, k2, -k2, k3, -k2, k4}``, ``kClampedCosine0..2 = 1, 2/3, 1/4``
  ("clamped cosine convolution coefs, pre-divided by PI"), ``SHEvalLinearL0L1``, ``SHEvalLinearL2``,
  ``SampleSH9`` and ``PackSH``.
* Packing of a ``SphericalHarmonicsL2`` into ``unity_SHAr..unity_SHC``: ``SphericalHarmonicMath``
  (HDRP / core C#: ``PremultiplyCoefficients`` with ``ks``, ``PackCoefficients``, and
  ``UndoCosineRescaling`` whose comment names the engine's
  ``SphericalHarmonicsL2::kNormalizationConstants = {c0, -c1, c1, -c1, c2, -c2, c3, -c2, c4}``
  with ``c_l = k_l * kClampedCosine_l``).  After Peter-Pike Sloan, "Stupid Spherical Harmonics
  (SH) Tricks", ``SetSHEMapConstants``.
* URP ``SampleSH`` (``GlobalIllumination.hlsl``): ``max(0, SampleSH9(coeffs, N))``.

Conventions
-----------
* Coefficient order and sign follow Unity's ``SphericalHarmonicsL2`` (Sloan's real SH with the
  Condon-Shortley phase)::

      i : 0    1     2     3     4      5      6            7      8
      Y : k0  -k1 y  k1 z  -k1 x  k2 xy  -k2 yz  k3 (3z^2-1)  -k2 xz  k4 (x^2-y^2)

* ``coeffs9`` arrays are ``(9, 3)`` (coefficient, RGB): the *radiance* projection
  ``L_i = integral of L(w) Y_i(w) dw`` (no cosine convolution).  ``pack_unity_sh`` applies the
  cosine-lobe convolution divided by pi (``1, 2/3, 1/4`` per band) and the basis constants, so
  ``sample_sh`` returns irradiance / pi: for a constant sky of radiance ``c`` it returns ``c``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.vec import FloatArray, as_f64

# SH basis constants (Unity core SphericalHarmonics.hlsl kSHBasis0..4).
K0 = 0.28209479177387814347  # {0, 0}: 1/2 sqrt(1/pi)
K1 = 0.48860251190291992159  # {1, m}: 1/2 sqrt(3/pi)
K2 = 1.09254843059207907054  # {2,-2}, {2,-1}, {2,1}: 1/2 sqrt(15/pi)
K3 = 0.31539156525252000603  # {2, 0}: 1/4 sqrt(5/pi)
K4 = 0.54627421529603953527  # {2, 2}: 1/4 sqrt(15/pi)

#: Unity's signed basis constants per coefficient (``kSHBasisCoef`` / C# ``ks``).
SH_BASIS_COEF = np.array([K0, -K1, K1, -K1, K2, -K2, K3, -K2, K4])

#: Clamped-cosine convolution per band divided by pi (``kClampedCosine0..2``): A_l / pi with
#: A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4 (Ramamoorthi & Hanrahan 2001).
CLAMPED_COSINE_OVER_PI = np.array([1.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25, 0.25, 0.25, 0.25, 0.25])

#: ``SphericalHarmonicsL2::kNormalizationConstants`` as reconstructed from the C# inverse table.
SH_NORMALIZATION = SH_BASIS_COEF * CLAMPED_COSINE_OVER_PI

PACKED_NAMES = (
    "unity_SHAr",
    "unity_SHAg",
    "unity_SHAb",
    "unity_SHBr",
    "unity_SHBg",
    "unity_SHBb",
    "unity_SHC",
)


def sh_basis(dirs: ArrayLike) -> FloatArray:
    """Unity-order, Unity-sign real SH basis ``Y_i(w)`` for unit directions ``(n, 3)`` -> ``(n, 9)``."""
    d = as_f64(dirs)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    return np.stack(
        [
            np.full_like(x, K0),
            -K1 * y,
            K1 * z,
            -K1 * x,
            K2 * x * y,
            -K2 * y * z,
            K3 * (3.0 * z * z - 1.0),
            -K2 * x * z,
            K4 * (x * x - y * y),
        ],
        axis=-1,
    )


def sphere_quadrature(n_theta: int = 64, n_phi: int = 128) -> tuple[FloatArray, FloatArray]:
    """Product quadrature on the unit sphere: Gauss-Legendre in ``cos(theta)`` times the uniform
    (trapezoid = exact for trigonometric polynomials) rule in ``phi``.

    Returns ``(dirs (m, 3), weights (m,))`` with ``sum(weights) = 4 pi``; exact for spherical
    polynomials of degree ``< min(2 n_theta, n_phi)``.
    """
    mu, w_mu = np.polynomial.legendre.leggauss(n_theta)
    phi = (np.arange(n_phi) + 0.5) * (2.0 * np.pi / n_phi)
    mu_g, phi_g = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(np.maximum(0.0, 1.0 - mu_g * mu_g))
    dirs = np.stack([s * np.cos(phi_g), s * np.sin(phi_g), mu_g], axis=-1).reshape(-1, 3)
    weights = (w_mu[:, None] * np.full(n_phi, 2.0 * np.pi / n_phi)[None, :]).reshape(-1)
    return dirs, weights


def project_sh9(
    radiance_fn: Callable[[FloatArray], ArrayLike] | None = None,
    *,
    samples: tuple[ArrayLike, ArrayLike] | tuple[ArrayLike, ArrayLike, ArrayLike] | None = None,
    n_theta: int = 64,
    n_phi: int = 128,
) -> FloatArray:
    """Project an environment's radiance onto Unity's L2 SH basis: ``L_i = integral L(w) Y_i(w) dw``.

    Give either ``radiance_fn(dirs (m, 3)) -> (m, 3)`` (integrated with ``sphere_quadrature``) or
    ``samples = (dirs (m, 3), radiance (m, 3)[, weights (m,)])``; without weights the samples are
    taken as uniform over the sphere (Monte Carlo, weight ``4 pi / m`` each).

    Returns ``(9, 3)`` radiance coefficients (no cosine convolution; see ``pack_unity_sh``).
    """
    if (radiance_fn is None) == (samples is None):
        raise ValueError("give exactly one of radiance_fn or samples")
    if radiance_fn is not None:
        dirs, weights = sphere_quadrature(n_theta, n_phi)
        radiance = as_f64(radiance_fn(dirs))
    else:
        assert samples is not None
        dirs = as_f64(samples[0])
        radiance = as_f64(samples[1])
        if len(samples) > 2:
            weights = as_f64(samples[2])  # type: ignore[misc]
        else:
            weights = np.full(dirs.shape[0], 4.0 * np.pi / dirs.shape[0])
    radiance = np.broadcast_to(radiance, (dirs.shape[0], 3))
    basis = sh_basis(dirs)
    return np.einsum("mi,mc,m->ic", basis, radiance, weights)


def convolve_cosine(coeffs9: ArrayLike) -> FloatArray:
    """Radiance SH -> irradiance/pi SH (multiply band l by ``A_l / pi``)."""
    return as_f64(coeffs9) * CLAMPED_COSINE_OVER_PI[:, None]


def pack_unity_sh(coeffs9: ArrayLike) -> dict[str, FloatArray]:
    """Pack ``(9, 3)`` radiance coefficients into Unity's seven ``float4`` shader constants.

    Steps (C# ``SphericalHarmonicMath``; the engine does the same for ``unity_SH*``):

    1. ``sh[c, i] = L[i, c] * kNormalizationConstants[i]``, i.e. cosine convolution / pi times the
       signed polynomial constants, so the shader evaluates a bare polynomial in ``N``.
    2. ``SHA{r,g,b} = (sh[3], sh[1], sh[2], sh[0] - sh[6])`` -- x, y, z and the constant term with
       the ``-1`` part of ``3 z^2 - 1`` folded in;
       ``SHB{r,g,b} = (sh[4], sh[5], 3 sh[6], sh[7])`` for ``(xy, yz, zz, zx)``;
       ``SHC = (sh_r[8], sh_g[8], sh_b[8], 1)`` for ``x^2 - y^2``.
    """
    c = as_f64(coeffs9)
    if c.shape != (9, 3):
        raise ValueError(f"coeffs9 must be (9, 3), got {c.shape}")
    sh = c * SH_NORMALIZATION[:, None]
    out: dict[str, FloatArray] = {}
    for ch, name in enumerate("rgb"):
        out[f"unity_SHA{name}"] = np.array([sh[3, ch], sh[1, ch], sh[2, ch], sh[0, ch] - sh[6, ch]])
        out[f"unity_SHB{name}"] = np.array([sh[4, ch], sh[5, ch], 3.0 * sh[6, ch], sh[7, ch]])
    out["unity_SHC"] = np.array([sh[8, 0], sh[8, 1], sh[8, 2], 1.0])
    return out


def sh_eval_linear_l0l1(normal: ArrayLike, packed: dict[str, ArrayLike]) -> FloatArray:
    """``SHEvalLinearL0L1``: ``dot(SHA{r,g,b}, float4(N, 1))`` -> ``(n, 3)``."""
    n = np.atleast_2d(as_f64(normal))
    va = np.concatenate([n, np.ones(n.shape[:-1] + (1,))], axis=-1)
    return np.stack([va @ as_f64(packed[f"unity_SHA{c}"]) for c in "rgb"], axis=-1)


def sh_eval_linear_l2(normal: ArrayLike, packed: dict[str, ArrayLike]) -> FloatArray:
    """``SHEvalLinearL2``: ``dot(SHB{r,g,b}, N.xyzz * N.yzzx) + SHC.rgb * (x^2 - y^2)`` -> ``(n, 3)``."""
    n = np.atleast_2d(as_f64(normal))
    x, y, z = n[..., 0], n[..., 1], n[..., 2]
    vb = np.stack([x * y, y * z, z * z, z * x], axis=-1)
    x2 = np.stack([vb @ as_f64(packed[f"unity_SHB{c}"]) for c in "rgb"], axis=-1)
    vc = (x * x - y * y)[..., None]
    return x2 + as_f64(packed["unity_SHC"])[:3] * vc


def sample_sh(normal: ArrayLike, packed: dict[str, ArrayLike] | ArrayLike) -> FloatArray:
    """URP ``SampleSH(normalWS)``: ``max(0, SHEvalLinearL0L1 + SHEvalLinearL2)`` -> ``(n, 3)``.

    ``packed`` is the dict from ``pack_unity_sh`` (or a ``(9, 3)`` radiance coefficient array, packed
    on the fly).  ``normal`` is ``(n, 3)`` (or ``(3,)``), unit length, world space.  The value is
    irradiance / pi (a white sky of radiance 1 gives 1) -- the "URP units" ambient that URP
    multiplies by ``brdfData.diffuse`` with no further 1/pi.
    """
    if not isinstance(packed, dict):
        packed = pack_unity_sh(packed)
    res = sh_eval_linear_l0l1(normal, packed) + sh_eval_linear_l2(normal, packed)
    return np.maximum(res, 0.0)


def irradiance_over_pi_bruteforce(
    radiance_fn: Callable[[FloatArray], ArrayLike], normal: ArrayLike, n_theta: int = 256, n_phi: int = 512
) -> FloatArray:
    """Independent check: ``(1/pi) integral L(w) max(0, N.w) dw`` by direct quadrature -> ``(n, 3)``.

    (The clamped cosine is only C0, so this converges slowly -- O(1/n_theta^2) -- use a fine grid.)
    """
    dirs, weights = sphere_quadrature(n_theta, n_phi)
    rad = np.broadcast_to(as_f64(radiance_fn(dirs)), (dirs.shape[0], 3))
    n = np.atleast_2d(as_f64(normal))
    cos = np.maximum(n @ dirs.T, 0.0)  # (n, m)
    return (cos * weights[None, :]) @ rad / np.pi


def l2_truncation_bound(max_radiance: float, n_mu: int = 200001) -> float:
    """Rigorous bound on ``|E_true/pi - E_L2/pi|`` for any environment with ``|L| <= max_radiance``.

    The error kernel is ``K(mu) - K_2(mu)`` with ``K = max(0, mu)/pi`` and ``K_2`` its l <= 2 Legendre
    truncation (``sum (2l+1)/(4 pi) k_l P_l`` with ``k_l = 1, 2/3, 1/4``); the bound is
    ``max|L| * 2 pi integral_{-1}^{1} |K - K_2| dmu``.
    """
    mu = np.linspace(-1.0, 1.0, n_mu)
    p0 = np.ones_like(mu)
    p1 = mu
    p2 = 0.5 * (3.0 * mu * mu - 1.0)
    k2 = (1.0 / (4.0 * np.pi)) * (1.0 * p0 + 3.0 * (2.0 / 3.0) * p1 + 5.0 * 0.25 * p2)
    kernel = np.maximum(mu, 0.0) / np.pi
    integrand = np.abs(kernel - k2)
    integral = np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(mu))
    return float(max_radiance * 2.0 * np.pi * integral)
