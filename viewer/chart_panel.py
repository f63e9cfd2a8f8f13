"""The scene's chart (viewer/chart.py: volume per iteration, vertices and error per resampling
round, the frames' turn along a sweep) in the panel as an ImPlot plot, from the same Chart data
the picture's corner shows: there it is a fixed image, the same in the window and a PNG; here it
can be hovered for values, zoomed and panned."""

from __future__ import annotations

import numpy as np
from imgui_bundle import imgui, implot

PLOT_HEIGHT = 190.0  # points


def ensure_context() -> None:
    """ImPlot's context, once, after imgui's (App creates imgui's)."""
    if implot.get_current_context() is None:
        implot.create_context()


def draw_chart(chart, ui_scale: float = 1.0, remember=lambda key: None) -> None:
    """The chart as a plot: its series on the left axis, and on a second (right) axis the ones
    the chart puts there (resampling's error beside its vertex counts)."""
    if chart is None or not chart.series:
        return
    if not imgui.collapsing_header("chart", imgui.TreeNodeFlags_.default_open):
        return
    right = any(s.axis == "right" for s in chart.series)
    flags = implot.Flags_.no_title if hasattr(implot, "Flags_") else 0
    imgui.text_wrapped(chart.title)
    if not implot.begin_plot("##chart", imgui.ImVec2(-1.0, PLOT_HEIGHT * ui_scale), flags):
        return
    implot.setup_axes(chart.x_label, "")
    if right:
        implot.setup_axis(implot.ImAxis_.y2, "", implot.AxisFlags_.aux_default)
    xs = np.asarray(chart.x, np.float64)
    for series in chart.series:
        ys = np.asarray(series.values, np.float64)
        n = min(len(xs), len(ys))
        implot.set_axes(implot.ImAxis_.x1, implot.ImAxis_.y2 if series.axis == "right" else implot.ImAxis_.y1)
        spec = implot.Spec(line_color=imgui.ImVec4(*series.color, 1.0), line_weight=2.0)
        implot.plot_line(series.label, xs[:n], ys[:n], spec)
    implot.end_plot()
    remember("chart")  # the plot's rectangle (the window tests look for it)
