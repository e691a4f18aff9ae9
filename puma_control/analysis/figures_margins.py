"""A fixed left margin that still fits wide tick labels.

The figures' panels have fixed margins (:data:`~puma_control.analysis.figures.PANEL_MARGINS`),
which a layout engine would otherwise compute at every draw. Their left margin holds the y
label and tick labels of about 7 digits and a sign; :func:`fit_left_margin` widens it, before the figure
is drawn, for panels whose tick labels are wider. The labels' widths are summed from the
font's advance widths (kept per character), so this costs no text layout.
"""

from __future__ import annotations

import functools
from typing import Any

import matplotlib as mpl
from matplotlib.font_manager import FontProperties, findfont, get_font
from matplotlib.ft2font import LoadFlags

from puma_control.analysis.figures_ticks import in_view_ticks

LABEL_SPACING_PT = 3.5 + 3.5 + 4.0
"""Tick length, tick-label pad and y-label pad (matplotlib's defaults), in [pt]."""

EDGE_SLACK_PT = 3.0
"""Room kept between the y label and the figure's edge, in [pt] (also covers kerning and
the rounding of the estimate)."""


@functools.lru_cache(maxsize=512)
def _advance_pt(character: str, family: tuple[str, ...], size_pt: float) -> float:
    """Advance width of one character in the tick labels' font, in [pt]."""
    font = get_font(findfont(FontProperties(family=list(family), size=size_pt)))
    font.set_size(size_pt, 72)  # 72 dpi: the advance comes out in points
    return font.load_char(ord(character), flags=LoadFlags.NO_HINTING).linearHoriAdvance / 65536


def text_width_pt(text: str, size_pt: float) -> float:
    """Width of ``text`` in the default font family at ``size_pt``, in [pt], from the
    characters' advance widths (without kerning, which narrows it slightly).

    Args:
        text: Plain text (no mathtext).
        size_pt: Font size, in [pt].
    """
    family = tuple(mpl.rcParams["font.family"])
    return sum(_advance_pt(character, family, size_pt) for character in text)


def widest_tick_label_pt(axis: Any) -> float:
    """Width of the widest y tick label that ``axis`` will draw, in [pt]; mathtext labels
    (logarithmic axes: short powers of ten) count as zero.

    Args:
        axis: A 2-D matplotlib ``Axes`` with its data plotted.
    """
    y_axis = axis.yaxis
    low, high = sorted(y_axis.get_view_interval())
    locations = [loc for loc in y_axis.get_majorticklocs() if low <= loc <= high]
    labels = y_axis.get_major_formatter().format_ticks(locations)
    size = FontProperties(size=mpl.rcParams["ytick.labelsize"]).get_size_in_points()
    plain = [label for label in labels if "$" not in label]
    return max((text_width_pt(label, size) for label in plain), default=0.0)


def fit_left_margin(figure: Any) -> None:
    """Widen the figure's left margin where a panel's y tick labels need more room than it
    has (never narrow it), keeping the right margin: call it once the panels hold their data.

    Args:
        figure: A figure with fixed margins (``figure.subplots_adjust``).
    """
    width = figure.get_figwidth()
    label_size = FontProperties(size=mpl.rcParams["axes.labelsize"]).get_size_in_points()
    panels = [axis for axis in figure.axes if axis.name == "rectilinear"]
    if not panels:
        return
    widest = max(widest_tick_label_pt(axis) for axis in panels)
    needed = (widest + LABEL_SPACING_PT + 1.2 * label_size + EDGE_SLACK_PT) / 72.0  # in [inch]
    if needed > figure.subplotpars.left * width:
        figure.subplots_adjust(left=needed / width)


def finish_layout(figure: Any) -> None:
    """Once the panels hold their data: make only the ticks they draw
    (:func:`~puma_control.analysis.figures_ticks.in_view_ticks`) and widen the left margin
    for wide tick labels (:func:`fit_left_margin`).

    Args:
        figure: A figure with fixed margins.
    """
    in_view_ticks(figure)
    fit_left_margin(figure)
