"""The probe's input arrays: an .npz that is not one, holds pickles, no arrays, non-finite values
or misshaped ones is refused at the file (``customlit probe``) or with the documented exception
type (the Python API), and nothing is written."""

from __future__ import annotations

import numpy as np
import pytest
from cli_errors import fails_cleanly

from conftest import ROOT
from customlit.errors import CustomLitError

LIT = str(ROOT / "graphs" / "lit.yaml")


@pytest.mark.parametrize("kind", ["not_npz", "pickle", "empty", "nan", "misshaped", "single_array"])
def test_probe_command_bad_inputs(run_cli, tmp_path, kind):
    path = tmp_path / "in.npz"
    good = {"N": np.tile([[0.0, 0.0, 1.0]], (4, 1)), "V": np.tile([[0.0, 0.0, 1.0]], (4, 1)),
            "L": np.tile([[0.0, 0.0, 1.0]], (4, 1)), "light_color": np.ones((4, 3))}
    if kind == "not_npz":
        path.write_text("hello", encoding="utf-8")
    elif kind == "pickle":
        np.savez(path, N=np.array([object()], dtype=object))
    elif kind == "empty":
        np.savez(path)
    elif kind == "nan":
        np.savez(path, **dict(good, V=np.full((4, 3), np.nan)))
    elif kind == "misshaped":
        np.savez(path, **dict(good, L=np.ones((4, 2))))
    else:
        path = tmp_path / "in.npy"
        np.save(path, np.ones((4, 3)))
    code, _, err = run_cli("probe", LIT, "--inputs", path, "--out", tmp_path / "o.npy")
    words = {"not_npz": "not an .npz", "pickle": "not an .npz", "empty": "holds no arrays", "nan": "not finite",
             "misshaped": "shape (4, 2)", "single_array": "one array"}[kind]
    fails_cleanly(code, err, f"{path}:1:1:", words)
    assert not (tmp_path / "o.npy").exists()


def test_probe_api_raises_the_documented_type():
    from customlit.render.probe import probe

    with pytest.raises(CustomLitError, match="not finite at row 1"):
        probe(LIT, {"N": np.array([[0, 0, 1.0], [0, 0, np.inf]]), "V": np.ones((2, 3)), "L": np.ones((2, 3)),
                    "light_color": np.ones((2, 3))})
    assert issubclass(CustomLitError, ValueError)  # callers that caught ValueError keep working

