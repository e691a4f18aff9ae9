"""Shared fixtures: the PUMA models and random states."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma

PUMA_CASES = [("true", "locked"), ("planar", "locked"), ("true", "free"), ("planar", "free")]


@pytest.fixture(scope="session")
def puma_models():
    """All four PUMA models, keyed by (variant, wrist)."""
    return {case: load_puma(*case) for case in PUMA_CASES}


def random_state(model, rng: np.random.Generator, *, speed: float = 2.0):
    """A random (q, v, a) inside the joint limits (finite ones) and with moderate rates."""
    low = np.maximum(model.lower_position_limit, -np.pi)
    high = np.minimum(model.upper_position_limit, np.pi)
    q = rng.uniform(low, high)
    v = rng.uniform(-speed, speed, model.nv)
    a = rng.uniform(-5.0, 5.0, model.nv)
    return q, v, a
