"""The paper picture: the ink seen from above, at its widths, over the planned strokes."""

import os

from matplotlib import collections
from matplotlib import figure as figure_lib
from matplotlib import patches
import numpy as np

from robowriter_dmc.planning.surfaces import projection
from robowriter_dmc.rendering import files

# The narrowest ink line, points; a run of ink is drawn in pieces, each of one
# width, where its width changes by more than a step.
_MIN_INK_PT = 1.4
_WIDTH_STEP_M = 2.5e-4


def plot(task, path, title=None, bounds=None):
  """Draws the ink seen from above, at its widths, over the planned strokes and the area, to `path`.

  A stroke 6 mm wide is 6 mm of the picture's paper wide; the narrowest line
  is `_MIN_INK_PT` (a 0.5 mm ballpoint line is thinner than that). A
  brush's planned strokes are drawn as thin lines, so its thick and thin show
  over them, and its thinnest ink as it is.

  Args:
    task: a `WritingTask` after (part of) an episode.
    path: the picture's file; its extension gives the format.
    title: the picture's title; a default says what is drawn.
    bounds: (x_min, y_min, x_max, y_max) of the paper to show, m: a close-up.
      None shows the writing area and a margin.

  Raises:
    ValueError: if `bounds` is not four numbers with x_min < x_max and y_min < y_max.
  """
  if bounds is not None:
    if (np.shape(bounds) != (4,) or not np.all(np.isfinite(bounds)) or
        not (bounds[0] < bounds[2] and bounds[1] < bounds[3])):
      raise ValueError(f"bounds must be (x_min, y_min, x_max, y_max) in m, with x_min < x_max "
                       f"and y_min < y_max; got {bounds!r}")
  is_brush = task.pen_mode == "brush"
  # A bare Figure, not pyplot: drawing a file must not change a notebook's backend.
  figure = figure_lib.Figure(figsize=(10, 5.6), dpi=120)
  axes = figure.subplots()
  area = task.area
  axes.add_patch(patches.Rectangle((area.x_min_m, area.y_min_m), area.x_max_m - area.x_min_m,
                                   area.y_max_m - area.y_min_m, fill=False, lw=1, ec="0.6",
                                   ls="--"))
  # Seen from above, or along a standing mug's projection: where the ink lies on the layout plane.
  down = projection.of(task.surface).is_down
  if down:  # what the arm cannot reach round its base
    axes.add_patch(patches.Circle((0, 0), area.min_base_distance_m, color="0.9", zorder=0))
  for polyline in task.plan_polylines():
    polyline = projection.layout_points(task.surface, polyline)
    axes.plot(polyline[:, 0], polyline[:, 1], color="0.75", lw=0.8 if is_brush else 4,
              solid_capstyle="round")
  ink_lines = task.ink_polylines() if down else [task.on_layout(p) for p in task.ink_polylines()]
  pieces, widths = ink_pieces(ink_lines, task.ink_widths())
  ink = axes.add_collection(collections.LineCollection(pieces, colors="#141a73",
                                                       capstyle="round", joinstyle="round"))
  axes.set_aspect("equal")
  x_min, y_min, x_max, y_max = bounds if bounds is not None else (
      area.x_min_m - 0.03, area.y_min_m - 0.03, area.x_max_m + 0.03, area.y_max_m + 0.03)
  axes.set_xlim(x_min, x_max)
  axes.set_ylim(y_min, y_max)
  axes.set_xlabel("x (m)" if down else "u (m), across the projection")
  axes.set_ylabel("y (m)" if down else "v (m)")
  axes.set_title(title or "ink (dark) over the planned strokes (grey), " + (
      "seen from above" if down else "on the layout plane, along the projection"))
  figure.tight_layout()
  axes.apply_aspect()  # the axes' final box: its scale in points per metre
  origin, metre = axes.transData.transform([[0.0, 0.0], [1.0, 0.0]])
  points_per_m = (metre - origin)[0] * 72 / figure.dpi
  ink.set_linewidths(np.maximum(widths * points_per_m, 0.0 if is_brush else _MIN_INK_PT))
  with files.atomic_path(path) as temporary:
    figure.savefig(temporary, format=os.path.splitext(path)[1][1:] or "png")


def ink_pieces(polylines, widths):
  """The ink seen from above as (N, 2) polylines of about one width each, and (K,) their widths, m.

  A piece ends where its run's width, in steps of `_WIDTH_STEP_M`,
  changes, and the next starts there: a pen's run is one piece.
  """
  pieces, piece_widths = [], []
  for line, width in zip(polylines, widths):
    level = np.round(width / _WIDTH_STEP_M)
    starts = np.flatnonzero(np.diff(level, prepend=np.nan))
    for start, stop in zip(starts, np.append(starts[1:], len(line) - 1)):
      pieces.append(line[start:stop + 1, :2])
      piece_widths.append(width[start:stop + 1].mean())
  return pieces, np.array(piece_widths)
