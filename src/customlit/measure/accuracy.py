"""A lighting model's accuracy against its ground truth, as the model's own spec names it.

A :class:`~customlit.defs.models.ModelSpec`'s ``accuracy`` is ``"module:function"`` (resolved
here, so the model table stays data and imports no instrument), called as
``function(options, quick) -> Accuracy``. ``customlit bench`` charts every option set of every
model that has one, so a new model or option joins the charts with no edit to the bench."""

from __future__ import annotations

import dataclasses
import importlib

import numpy as np

from customlit.defs.models import ModelSpec


@dataclasses.dataclass(frozen=True)
class Accuracy:
    """One option set's error: ``value`` (lower is better) in the unit ``metric`` names, against
    ``truth`` (what the model is measured against)."""

    value: float
    metric: str
    truth: str


def rel_l2(got: np.ndarray, want: np.ndarray, weight: np.ndarray | None = None) -> float:
    """``|got - want| / |want|`` over every sample and channel (weighted per sample when given)."""
    w = np.ones(len(want)) if weight is None else np.asarray(weight, dtype=np.float64)
    diff = ((np.asarray(got, np.float64) - want) ** 2).sum(axis=-1) if want.ndim > 1 else (got - want) ** 2
    ref = (np.asarray(want, np.float64) ** 2).sum(axis=-1) if want.ndim > 1 else want ** 2
    return float(np.sqrt((w * diff).sum() / max((w * ref).sum(), 1e-300)))


def evaluator(spec: ModelSpec):
    """The model's accuracy function, or None when it names none (its option sets get a cost only)."""
    if spec.accuracy is None:
        return None
    module, _, name = spec.accuracy.partition(":")
    return getattr(importlib.import_module(module), name)


def model_accuracy(spec: ModelSpec, options: dict, quick: bool = False) -> Accuracy | None:
    fn = evaluator(spec)
    return None if fn is None else fn(options, quick)
