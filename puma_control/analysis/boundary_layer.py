"""Post-run statistics of a sliding controller's boundary layer: when ``s`` reached the layer
``|s| <= φ``, how long it stayed inside, its RMS and its largest excursion ``|s| / φ``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.metrics import rms
from puma_control.errors import InvalidInputError


@dataclass(frozen=True, eq=False)
class BoundaryLayerStatistics:
    """How a run's sliding variable sat in the boundary layer, per joint.

    Attributes:
        reach_time: First time with ``|s_j| <= φ_j``, in [s], shape (nv,); NaN if never.
        in_layer_fraction: Fraction of the samples from ``reach_time`` on with
            ``|s_j| <= φ_j``, in [0, 1], shape (nv,) (0 if never reached).
        rms_s: Time-weighted RMS of s over the whole run, in [rad/s], shape (nv,).
        max_ratio: Largest ``|s_j| / φ_j`` after ``reach_time``, shape (nv,) (> 1: the
            state left the layer); NaN if never reached.
    """

    reach_time: np.ndarray
    in_layer_fraction: np.ndarray
    rms_s: np.ndarray
    max_ratio: np.ndarray

    @property
    def stayed_inside(self) -> np.ndarray:
        """Per joint: reached the layer and never left it, shape (nv,) of bool."""
        return np.isfinite(self.reach_time) & (self.in_layer_fraction == 1.0)


def boundary_layer_statistics(t: np.ndarray, s: np.ndarray, phi: np.ndarray) -> BoundaryLayerStatistics:
    """Reaching time, time in the layer after it, RMS of s and the largest ``|s| / φ``.

    Args:
        t: Sample times, in [s], shape (N,), uniformly sampled (fractions count samples).
        s: Sliding variable, in [rad/s], shape (N, nv).
        phi: Boundary-layer width, in [rad/s], shape (N, nv) or (nv,) (constant), > 0.
    """
    s = np.asarray(s, dtype=np.float64)
    phi = np.broadcast_to(np.asarray(phi, dtype=np.float64), s.shape)
    if s.ndim != 2 or np.asarray(t).shape != (s.shape[0],):
        raise InvalidInputError(
            f"s must have shape (N, nv) with N = len(t), got {s.shape} and t of shape {np.shape(t)}"
        )
    if (phi <= 0).any():
        raise InvalidInputError("phi must be > 0")
    ratio = np.abs(s) / phi
    inside = ratio <= 1.0
    nv = s.shape[1]
    reach = np.full(nv, np.nan)
    fraction = np.zeros(nv)
    worst = np.full(nv, np.nan)
    for j in range(nv):
        hits = np.flatnonzero(inside[:, j])
        if hits.size:
            first = hits[0]
            reach[j] = t[first]
            fraction[j] = inside[first:, j].mean()
            worst[j] = ratio[first:, j].max()
    return BoundaryLayerStatistics(
        reach_time=reach, in_layer_fraction=fraction, rms_s=np.asarray(rms(t, s)), max_ratio=worst
    )
