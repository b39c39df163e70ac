"""A recorded hand on the writing area: its traces sized to fit, in the order they were written.

`place` sizes and centres a `Recording` as a drawing is (`drawing.fit`),
and makes of its traces the `layout.Layout` the planner writes: one stroke
per pen-down trace, straight segments through its points, in the recorded
order (a hand's order is its writing order: it is never re-sorted). Each
stroke keeps its trace's times, from the trace's start, and its force
(`layout.Stroke.time_s`, `force`), for the recorded timing and the brush.
"""

import dataclasses

import numpy as np

from robowriter_dmc.planning import drawing as drawing_lib
from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning.handwriting import recording as recording_lib

# Points closer than this are one point: the later one is left out.
_SAME_POINT_M = 1e-9


@dataclasses.dataclass(frozen=True)
class Handwriting:
  """A recorded hand on the writing area.

  Attributes:
    layout: the `layout.Layout` written: a stroke per trace, in the
      recorded order, with the trace's times and force where it has them.
    recording: the `handwriting.Recording` it was made from (its
      `source` says from where).
    placement: its `drawing.Placement` on the area (the recording's metres
      to the area's).
    dots: how many traces were a single point (a pen touched and lifted):
      they draw nothing and are left out.
  """
  layout: layout_lib.Layout
  recording: recording_lib.Recording
  placement: drawing_lib.Placement
  dots: int

  @property
  def timed_strokes(self):
    """How many strokes carry their recorded times (the rest are timed by the look-ahead)."""
    return sum(s.time_s is not None for s in self.layout.strokes)

  @property
  def pressed_strokes(self):
    """How many strokes carry their recorded force (the rest a brush presses nominally)."""
    return sum(s.force is not None for s in self.layout.strokes)


def _stroke(trace, placement, index):
  """The trace as a `layout.Stroke` on the area, or None if it is a single point."""
  xy = placement.apply([trace.xy_m * [1.0, -1.0]])[0]  # y up, as `place` hands it to `fit`
  step = np.linalg.norm(np.diff(xy, axis=0), axis=1)
  kept = np.concatenate([[True], step > _SAME_POINT_M])
  if kept.sum() < 2:
    return None
  xy = xy[kept]
  time_s = None
  if trace.time_s is not None:
    time_s = trace.time_s[kept] - trace.time_s[0]
    if not time_s[-1] > 0:  # times that never advance say nothing of the pace
      time_s = None
  force = None if trace.force is None else trace.force[kept]
  return layout_lib.Stroke(segments=tuple(np.stack([a, b]) for a, b in zip(xy[:-1], xy[1:])),
                           char="", char_index=index, time_s=time_s, force=force)


def place(recording, area=None, height_m=None, width_m=None):
  """The recording sized and centred on the writing area, as a `Handwriting`.

  Args:
    recording: a `handwriting.Recording`.
    area: the `layout.WritingArea`; the course brief's by default.
    height_m, width_m: the written height or width, metres (one or
      neither); by default as large as fits.

  Raises:
    ValueError: a size that does not fit (`drawing.fit`), or a recording
      whose traces are all single points.
  """
  # `fit` takes a drawing's units with y down, as SVG has them; a recording's y is up.
  (x0, y0), (x1, y1) = recording.bounds()
  placement = drawing_lib.fit(np.array([x0, -y1]), np.array([x1, -y0]), area, height_m, width_m)
  strokes = [_stroke(trace, placement, i) for i, trace in enumerate(recording.traces)]
  kept = [s for s in strokes if s is not None]
  if not kept:
    raise ValueError(f"the recording's {len(strokes)} traces are each a single point: "
                     "there is nothing to write")
  kept = [dataclasses.replace(s, char_index=i) for i, s in enumerate(kept)]
  return Handwriting(layout_lib.Layout(strokes=tuple(kept), boxes=(),
                                       height_m=placement.height_m),
                     recording, placement, dots=len(strokes) - len(kept))
