"""Confidence intervals for the fraction of sweep points at which something holds.

Wilson's score interval (Wilson 1927) for ``k`` successes in ``n`` independent trials, with
``p = k / n`` and ``z`` the standard normal quantile of ``(1 + confidence) / 2``:

    centre    = (p + z^2 / (2 n)) / (1 + z^2 / n)
    half      = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / (4 n^2))
    interval  = [centre - half, centre + half]

Unlike the normal approximation ``p +- z sqrt(p (1 - p) / n)`` it stays inside [0, 1] and
does not collapse to a point when ``k = 0`` or ``k = n`` (the cases a claim that always or
never holds produces), and its coverage is close to nominal already for small ``n``.
"""

from __future__ import annotations

import math
from statistics import NormalDist

from puma_control.errors import InvalidInputError


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    Args:
        successes: Number of successes k, 0 <= k <= n.
        trials: Number of trials n, >= 1.
        confidence: Two-sided confidence level, in (0, 1).

    Returns:
        ``(low, high)``, both in [0, 1].

    Raises:
        InvalidInputError: Counts or confidence out of range.
    """
    if isinstance(trials, bool) or int(trials) != trials or trials < 1:
        raise InvalidInputError(f"trials must be an integer >= 1, got {trials!r}")
    if int(successes) != successes or not 0 <= successes <= trials:
        raise InvalidInputError(f"successes must be an integer in [0, {trials}], got {successes!r}")
    if not 0.0 < confidence < 1.0:
        raise InvalidInputError(f"confidence must be in (0, 1), got {confidence}")
    n, p = float(trials), successes / trials
    z = NormalDist().inv_cdf(0.5 * (1.0 + confidence))  # the standard library's: scipy.stats takes seconds to import
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2.0 * n)) / denominator
    half = z / denominator * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)
