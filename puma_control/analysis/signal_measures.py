"""Generic measures of sampled signals: oscillation, decay rate, phase, largest rise, and the
share of time one signal exceeds another.

Each works on uniformly or non-uniformly sampled 1-D signals given as numpy arrays; the
tests check each against a synthetic signal with a known answer.
"""

from __future__ import annotations

import numpy as np


def largest_rise(signal: np.ndarray) -> float:
    """The largest increase of ``signal`` over any earlier value: ``max_k (x_k - min_{i<=k} x_i)``,
    in the signal's unit; 0 for a non-increasing signal.

    Args:
        signal: The samples, shape (N,).
    """
    x = np.asarray(signal, dtype=np.float64)
    return float(np.max(x - np.minimum.accumulate(x)))


def oscillation(t: np.ndarray, signal: np.ndarray, end: float, window: float) -> float:
    """RMS of the sample-to-sample change of ``signal`` over ``(end - window, end]``: large for
    an oscillation at any frequency up to the sampling rate, small for a slow drift.

    Args:
        t: Sample times, in [s], shape (N,).
        signal: The samples, shape (N,).
        end: End of the window, in [s].
        window: Its length, in [s].
    """
    mask = (t[1:] > end - window) & (t[1:] <= end)
    return float(np.sqrt(np.mean(np.diff(signal)[mask] ** 2)))


def decay_rate(t: np.ndarray, error: np.ndarray, start: float, end: float) -> float:
    """Decay rate [1/s] of an oscillating error: least-squares slope of ``-log|e|`` at its
    extrema in ``[start, end]`` (those above 1e-3 of the largest); NaN with fewer than 3.

    Args:
        t: Sample times, in [s], shape (N,).
        error: The oscillating signal, shape (N,).
        start: Start of the fit, in [s].
        end: End of the fit, in [s].
    """
    mask = (t >= start) & (t <= end)
    tt, e = t[mask], error[mask]
    slope = np.diff(e)
    extrema = np.flatnonzero(np.sign(slope[1:]) != np.sign(slope[:-1])) + 1
    extrema = extrema[np.abs(e[extrema]) > 1e-3 * np.abs(e).max()] if extrema.size else extrema
    if extrema.size < 3:
        return float("nan")
    fit = np.polyfit(tt[extrema], np.log(np.abs(e[extrema])), 1)
    return float(-fit[0])


def phase_deg(reference: np.ndarray, signal: np.ndarray) -> float:
    """Phase of ``signal`` relative to ``reference`` at the reference's dominant frequency
    (uniform samples, means removed), in [deg], in (-180, 180]; positive if ``signal`` leads.
    NaN with fewer than 8 samples.

    Args:
        reference: The reference signal, shape (N,).
        signal: The other signal, same samples, shape (N,).
    """
    if reference.size < 8:
        return float("nan")
    spectrum_reference = np.fft.rfft(reference - reference.mean())
    spectrum_signal = np.fft.rfft(signal - signal.mean())
    peak = 1 + int(np.argmax(np.abs(spectrum_reference[1:])))
    return float(np.degrees(np.angle(spectrum_signal[peak] / spectrum_reference[peak])))


def time_fraction_above(t: np.ndarray, mask: np.ndarray) -> float:
    """Share of the time span during which ``mask`` holds, in [0, 1] (each sample weighted by
    the time to the next one; the last sample counts for nothing).

    Args:
        t: Sample times, in [s], shape (N,).
        mask: Boolean samples, shape (N,).
    """
    steps = np.diff(t)
    if steps.size == 0 or steps.sum() <= 0:
        return float("nan")
    return float(np.sum(steps * mask[:-1]) / steps.sum())


def longest_interval(t: np.ndarray, mask: np.ndarray) -> float:
    """Length of the longest run of consecutive samples where ``mask`` holds, in [s] (from its
    first sample to the sample after its last; 0 if it never holds).

    Args:
        t: Sample times, in [s], shape (N,).
        mask: Boolean samples, shape (N,).
    """
    best, start = 0.0, None
    for k, value in enumerate(mask):
        if value and start is None:
            start = k
        if (not value or k == len(mask) - 1) and start is not None:
            # the run ends at sample k: the first False one, or the last sample
            best = max(best, float(t[k] - t[start]))
            start = None
    return best
