"""Pen paths to strokes on the writing area: sized to fit, placed, and ordered.

A drawing is a set of polylines, whatever made them: an SVG read by
`planning.svg`, or a recorded hand. They come in their own units with y
down, as SVG and tablets have it. `place` sizes and centres them on the
writing area as `layout.layout_text` does text; `ordered` joins and orders
them with vpype to cut the pen-up travel; `as_layout` makes of them the
`layout.Layout` the planner writes, exactly as it writes text.

The order is vpype's own pipeline (docs/drawings.md), each step at
`TOLERANCE_M` on the drawn size: `linemerge` joins the paths whose ends meet
(reversing one if that joins it), `linesimplify` drops the vertices that
bend the path by less, `reloop` moves the seam of each closed path (its
start and end, which meet) to a vertex picked at random, and `linesort`
orders the paths greedily, each starting nearest to where the last ended
(reversed if its end is nearer). Only drawings are ordered: text keeps its
writing order.
"""

import dataclasses
import logging

import numpy as np

from robowriter_dmc.planning import layout as layout_lib

# vpype's default tolerance for linemerge, linesimplify and reloop, 0.05 mm, on the drawn
# size: a tenth of the pen's 0.5 mm line, so what it joins or straightens does not show.
TOLERANCE_M = 5e-5
# The smallest height a drawing is drawn at: text's smallest cap height, for its reason.
MIN_HEIGHT_M = layout_lib.MIN_HEIGHT_M
# `reloop` picks each seam with numpy's global generator: seeded (and restored after), the
# same drawing gets the same order, and so the same trajectory, every time.
_RELOOP_SEED = 0
# Drawn lengths below this are one point: a path that short draws nothing.
_POINT_M = 1e-9


@dataclasses.dataclass(frozen=True)
class Placement:
  """Where a drawing goes: its points (u, v), y down, become (x0 + s (u - u0), y0 - s (v - v0)).

  Attributes:
    scale_m: metres per unit of the drawing.
    origin: (u0, v0), the drawing's point that lands at `centre_m`.
    centre_m: (x0, y0), where it lands, metres: the usable area's centre.
    height_m, width_m: the drawn size, metres.
  """
  scale_m: float
  origin: np.ndarray
  centre_m: np.ndarray
  height_m: float
  width_m: float

  def apply(self, polylines):
    """The (N, 2) polylines in metres on the writing area, y up."""
    flip = np.array([1.0, -1.0])
    return [self.centre_m + (np.asarray(p, dtype=float) - self.origin) * self.scale_m * flip
            for p in polylines]


def bounds(polylines):
  """(low, high): the (2,) corners of the box of all the polylines' points."""
  points = np.concatenate([np.asarray(p, dtype=float).reshape(-1, 2) for p in polylines])
  return points.min(axis=0), points.max(axis=0)


def fit(low, high, area=None, height_m=None, width_m=None):
  """Where a drawing whose box is `low`-`high` (its units, y down) goes on the writing area.

  Without `height_m` or `width_m` it is as large as fits the usable part of
  the area, as text is; with one, the other follows from its proportions.
  It is centred on the usable part.

  Args:
    low, high: (2,) corners of the drawing's box, in its units.
    area: the `layout.WritingArea`; the course brief's by default.
    height_m: the drawn height, metres, or None.
    width_m: the drawn width, metres, or None.

  Returns:
    A `Placement`.

  Raises:
    ValueError: both sizes given, a size of a side the drawing does not
      have (a flat drawing's height), a drawing that does not fit at the
      size asked for, or one drawn lower than `MIN_HEIGHT_M`.
  """
  area = area or layout_lib.WritingArea()
  x0, y0, x1, y1 = area.usable()
  room = np.array([x1 - x0, y1 - y0])
  size = np.asarray(high, dtype=float) - np.asarray(low, dtype=float)
  if height_m is not None and width_m is not None:
    raise ValueError(f"pass height or width, not both (got height={height_m} m and width="
                     f"{width_m} m): the other follows from the drawing's proportions")
  if not np.any(size > 0):
    raise ValueError("the drawing is a single point: it has nothing to draw")
  sides = {"height": (height_m, size[1]), "width": (width_m, size[0])}
  for name, (wanted, side) in sides.items():
    if wanted is not None and not side > 0:
      other = "width" if name == "height" else "height"
      raise ValueError(f"the drawing has no {name} (it is a flat line): {name}= cannot size "
                       f"it; pass {other}= or neither")
  if height_m is not None:
    scale = height_m / size[1]
  elif width_m is not None:
    scale = width_m / size[0]
  else:
    scale = min(room[i] / size[i] for i in (0, 1) if size[i] > 0)
  drawn = size * scale
  if np.any(drawn > room * (1 + 1e-9)):
    largest = min(room[i] / size[i] for i in (0, 1) if size[i] > 0) * size[1]
    raise ValueError(
        f"the drawing at {1e3 * drawn[1]:.1f} mm tall is {drawn[0]:.3f} m wide and "
        f"{drawn[1]:.3f} m tall; the usable area is {room[0]:.3f} m by {room[1]:.3f} m, so the "
        f"largest height that fits is {largest:.4f} m")
  if drawn[1] < MIN_HEIGHT_M * (1 - 1e-9):
    shape = (f"the drawing, {size[0] / size[1]:.4g} times as wide as it is tall,"
             if size[1] > 0 else "the drawing, a flat line,")
    sized = f" at width={width_m} m is" if width_m is not None else " fits the area only"
    raise ValueError(
        f"{shape}{sized} {1e3 * drawn[1]:.2f} mm tall, below the smallest height a drawing is "
        f"drawn at, {1e3 * MIN_HEIGHT_M:.0f} mm (text's smallest cap height): its lines would "
        "blur into one; draw it less wide, or taller")
  origin = (np.asarray(low, dtype=float) + np.asarray(high, dtype=float)) / 2
  centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
  return Placement(float(scale), origin, centre, float(drawn[1]), float(drawn[0]))


def place(polylines, area=None, height_m=None, width_m=None):
  """The polylines (their units, y down) sized and centred on the writing area, as `fit` says.

  Returns:
    (the (N, 2) polylines in metres, y up; their `Placement`).
  """
  placement = fit(*bounds(polylines), area, height_m, width_m)
  return placement.apply(polylines), placement


def _collection(polylines):
  import vpype  # here, not at the top: placing a recorded hand needs `fit`, not vpype (0.2 s)
  return vpype.LineCollection([p[:, 0] + 1j * p[:, 1] for p in polylines])


def ordered(polylines, tolerance_m=TOLERANCE_M):
  """The polylines (metres) joined, simplified and ordered by vpype to cut the pen-up travel.

  vpype's `linemerge`, `linesimplify`, `reloop` and `linesort` (the module's
  docstring says what each does), at `tolerance_m`.

  Returns:
    The (N, 2) polylines in the order to draw them.
  """
  import vpype
  import vpype_cli
  document = vpype.Document(_collection(polylines))
  # vpype's command line sets the root logger's level as it starts, and reloop draws from
  # numpy's global generator: both are put back as they were.
  state, level = np.random.get_state(), logging.getLogger().level
  np.random.seed(_RELOOP_SEED)
  try:
    tolerance = f"{tolerance_m!r}"  # no unit: the drawing's own, metres
    document = vpype_cli.execute(f"linemerge --tolerance {tolerance} "
                                 f"linesimplify --tolerance {tolerance} "
                                 f"reloop --tolerance {tolerance} linesort", document)
  finally:
    np.random.set_state(state)
    logging.getLogger().setLevel(level)
  lines = [line for layer in document.layers.values() for line in layer]
  return [np.column_stack([line.real, line.imag]) for line in lines]


def polylines_of(strokes_layout):
  """The (N, 2) vertices of each stroke of a layout of straight segments (`as_layout`'s)."""
  return [np.concatenate([s.segments[0][:1], *[g[1:] for g in s.segments]])
          for s in strokes_layout.strokes]


def pen_up_m(polylines):
  """The straight pen-up distance from each polyline's end to the next one's start, metres."""
  return float(_collection(polylines).pen_up_length()[0]) if len(polylines) > 1 else 0.0


def segment_count(polylines):
  """How many straight segments the polylines have."""
  return sum(max(len(p) - 1, 0) for p in polylines)


def drawn(polylines):
  """The polylines without repeated points, and without those that are one point."""
  kept = []
  for polyline in polylines:
    polyline = np.asarray(polyline, dtype=float)
    step = np.linalg.norm(np.diff(polyline, axis=0), axis=1)
    polyline = polyline[np.concatenate([[True], step > _POINT_M])]
    if len(polyline) >= 2:
      kept.append(polyline)
  return kept


def as_layout(polylines, height_m):
  """The `layout.Layout` that writes the polylines (metres, y up) in the order given.

  Each polyline is a stroke of straight segments; a stroke's `char` is ""
  and its `char_index` its place in the order. A drawing has no characters:
  `boxes` is empty.

  Args:
    polylines: (N, 2) arrays, metres, on the writing area.
    height_m: the drawn height, the layout's `height_m`.
  """
  strokes = tuple(
      layout_lib.Stroke(segments=tuple(np.stack([a, b]) for a, b in zip(p[:-1], p[1:])),
                        char="", char_index=index)
      for index, p in enumerate(drawn(polylines)))
  if not strokes:
    raise ValueError("the drawing has nothing to draw: every path is a single point")
  return layout_lib.Layout(strokes=strokes, boxes=(), height_m=float(height_m))


@dataclasses.dataclass(frozen=True)
class Drawing:
  """A drawing on the writing area: its strokes as the source ordered them, and as written.

  Attributes:
    layout: the `layout.Layout` written: the strokes joined and ordered by
      `ordered`.
    file_order: the `layout.Layout` of the strokes as the source has them
      (the report compares the two orders' travel).
    source: what it was read from, in words (a file's name, or "an SVG
      string").
    placement: its `Placement` on the area.
    segments_read: the straight segments read (curves cut at the drawn
      size, `planning.svg`).
  """
  layout: layout_lib.Layout
  file_order: layout_lib.Layout
  source: str
  placement: Placement
  segments_read: int

  @property
  def segments(self):
    """The straight segments written, after `linesimplify`."""
    return sum(len(s.segments) for s in self.layout.strokes)


def make(polylines_m, placement, source, segments_read):
  """The `Drawing` of polylines already placed (metres, y up), in the source's order.

  Raises:
    ValueError: nothing left to draw.
  """
  file_order = as_layout(polylines_m, placement.height_m)
  written = as_layout(ordered(drawn(polylines_m)), placement.height_m)
  return Drawing(written, file_order, source, placement, int(segments_read))
