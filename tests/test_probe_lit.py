"""The probe of graphs/lit.yaml against the independent numpy reference of URP Lit."""

from __future__ import annotations

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, assert_probe_matches

import customlit
from conftest import ROOT
from customlit.reference.lit import lit_direct, lit_indirect

LIT = str(ROOT / "graphs" / "lit.yaml")


def _unit(a):
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def random_samples(n: int, seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    N = _unit(rng.normal(size=(n, 3)))
    V = _unit(rng.normal(size=(n, 3)))
    L = _unit(rng.normal(size=(n, 3)))
    V = np.where((V * N).sum(1, keepdims=True) < 0, -V, V)  # the camera sees the front
    return {"N": N, "V": V, "L": L, "light_color": rng.uniform(0.2, 3.0, (n, 3)),
            "attenuation": rng.uniform(0.0, 1.0, n), "BaseColor": rng.uniform(0, 1, (n, 3)),
            "Metallic": rng.uniform(0, 1, n), "Smoothness": rng.uniform(0, 1, n)}


def adversarial_samples() -> dict[str, np.ndarray]:
    """docs/models.md 'Where models break', for lit: NoH -> 1 with tiny alpha, alpha -> 0, grazing
    NoL = NoV = 0, L = -V (H degenerate), BaseColor 0 and 1, denormal-sized inputs."""
    z = np.array([0.0, 0.0, 1.0])
    x = np.array([1.0, 0.0, 0.0])
    y = np.array([0.0, 1.0, 0.0])
    tilt = _unit(np.array([[0.0, 1e-3, 1.0]]))[0]
    rows = []
    for smooth in (0.0, 0.5, 0.999, 1.0):
        for metal in (0.0, 1.0):
            for color in (0.0, 1.0, 1e-40):
                for V, L in ((z, z), (z, tilt), (x, y), (x, -x), (_unit(np.array([1.0, 0, 1e-6])), z),
                             (z, _unit(np.array([1.0, 0.0, -1e-7]))), (z, -z), (tilt, tilt)):
                    rows.append((z, V, L, color, metal, smooth))
    N = np.array([r[0] for r in rows])
    return {"N": N, "V": np.array([r[1] for r in rows]), "L": np.array([r[2] for r in rows]),
            "light_color": np.ones((len(rows), 3)), "attenuation": np.ones(len(rows)),
            "BaseColor": np.array([[r[3]] * 3 for r in rows]), "Metallic": np.array([r[4] for r in rows]),
            "Smoothness": np.array([r[5] for r in rows])}


def reference(s):
    return lit_direct(s["N"], s["V"], s["L"], s["light_color"], s["attenuation"], s["BaseColor"], s["Metallic"],
                      s["Smoothness"])


@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_probe_matches_reference_lit(kind):
    s = random_samples(100_000) if kind == "random" else adversarial_samples()
    got = customlit.probe(LIT, s)
    assert got.shape == (len(s["N"]), 3) and got.dtype == np.float32
    assert_probe_matches(got, reference(s), LIT_TOLERANCE)
    assert (got >= 0).all()


def test_probe_handles_a_million_samples():
    s = random_samples(1_000_000, seed=7)
    got = customlit.probe(LIT, s)
    assert got.shape == (1_000_000, 3) and np.isfinite(got).all()
    idx = np.random.default_rng(0).choice(1_000_000, 20_000, replace=False)
    assert_probe_matches(got[idx], reference({k: v[idx] for k, v in s.items()}), LIT_TOLERANCE)


def test_indirect_matches_reference_sh_and_environment():
    s = random_samples(20_000, seed=3)
    s["Occlusion"] = np.random.default_rng(4).uniform(0, 1, 20_000)
    rng = np.random.default_rng(5)
    sh = rng.uniform(0.0, 0.3, (9, 3))
    sh[0] += 0.8  # keep the ambient positive
    env = (0.3, 0.6, 0.9)
    got = customlit.probe(LIT, {k: s[k] for k in ("N", "V", "BaseColor", "Metallic", "Smoothness", "Occlusion")},
                          indirect=True, sh=sh, env_color=env)
    want = lit_indirect(s["N"], s["V"], s["BaseColor"], s["Metallic"], s["Smoothness"], s["Occlusion"], sh,
                        env_radiance_fn=lambda d, p: np.broadcast_to(np.array(env), d.shape))
    assert_probe_matches(got, want, LIT_TOLERANCE)


def test_missing_and_misshaped_keys_are_named():
    s = random_samples(10)
    with pytest.raises(ValueError, match=r"missing sample key 'L' \(expected shape \(10, 3\)\)"):
        customlit.probe(LIT, {k: v for k, v in s.items() if k != "L"})
    with pytest.raises(ValueError, match=r"sample 'Smoothness' has shape \(10, 3\), expected \(10,\)"):
        customlit.probe(LIT, dict(s, Smoothness=np.zeros((10, 3))))
    with pytest.raises(ValueError, match="unknown sample key 'Smothness'.*Smoothness"):
        customlit.probe(LIT, dict(s, Smothness=np.zeros(10)))


def test_probe_cli(run_cli, tmp_path):
    s = random_samples(500)
    np.savez(tmp_path / "in.npz", **s)
    code, out, err = run_cli("probe", LIT, "--inputs", tmp_path / "in.npz", "--out", tmp_path / "out.npy")
    assert code == 0, err
    assert_probe_matches(np.load(tmp_path / "out.npy"), reference(s), LIT_TOLERANCE)
    np.savez(tmp_path / "bad.npz", **{k: v for k, v in s.items() if k != "V"})
    code, _, err = run_cli("probe", LIT, "--inputs", tmp_path / "bad.npz", "--out", tmp_path / "o2.npy")
    assert code == 2 and "missing sample key 'V'" in err and not (tmp_path / "o2.npy").exists()
