"""Text to strokes on the writing area: sizes, lines and centring.

The layout is flat and in metres, in the robot base frame's x-y plane. The
plane and the sphere tasks share it; a `Surface` then lifts it into space.
"""

import dataclasses

import numpy as np

from robowriter_dmc import glyphs as glyphs_lib

# Glyph units are cap heights (see `Glyph`). Lines are this far apart...
_LINE_PITCH = 1.8
# ...and a space is this wide: the grid font's own word spacing.
_SPACE_ADVANCE = 0.5
_DEFAULT_MAX_HEIGHT_M = 0.06


@dataclasses.dataclass(frozen=True)
class WritingArea:
  """The rectangle the ink must stay in, in the robot base frame (metres).

  The defaults are the course brief's: corners (0.5, 0.1) and (-0.5, 0.6).
  A vertical pen cannot reach close to the base axis, so the usable part
  also keeps `min_base_distance_m` from it (the facts sheet: about 0.2 m),
  and `margin_m` from every edge.
  """
  x_min_m: float = -0.5
  y_min_m: float = 0.1
  x_max_m: float = 0.5
  y_max_m: float = 0.6
  margin_m: float = 0.02
  min_base_distance_m: float = 0.2

  def __post_init__(self):
    if not (self.x_min_m < self.x_max_m and self.y_min_m < self.y_max_m):
      raise ValueError(f"the writing area needs x_min < x_max and y_min < y_max, got {self}")

  @property
  def centre(self):
    """(x, y) of the rectangle's centre, metres."""
    return np.array([(self.x_min_m + self.x_max_m) / 2, (self.y_min_m + self.y_max_m) / 2])

  def usable(self):
    """(x_min, y_min, x_max, y_max) of the part the layout may fill, metres."""
    y_min = max(self.y_min_m, self.min_base_distance_m) + self.margin_m
    return (self.x_min_m + self.margin_m, y_min,
            self.x_max_m - self.margin_m, self.y_max_m - self.margin_m)

  def contains(self, xy, tolerance_m=1e-9):
    """Whether each of the (N, 2) points lies in the rectangle."""
    xy = np.atleast_2d(xy)
    return ((xy[:, 0] >= self.x_min_m - tolerance_m) & (xy[:, 0] <= self.x_max_m + tolerance_m) &
            (xy[:, 1] >= self.y_min_m - tolerance_m) & (xy[:, 1] <= self.y_max_m + tolerance_m))


@dataclasses.dataclass(frozen=True)
class Stroke:
  """One pen-down stroke of the layout.

  Attributes:
    segments: Bezier control-point arrays, (degree + 1, 2), metres.
    char: the character the stroke belongs to.
    char_index: that character's index in the text.
  """
  segments: tuple
  char: str
  char_index: int


@dataclasses.dataclass(frozen=True)
class Layout:
  """Strokes in writing order, with each character's box.

  Attributes:
    strokes: `Stroke`s, characters in reading order and each character's
      strokes in the font's stroke order.
    boxes: one (char, char_index, (x_min, y_min), (x_max, y_max)) per drawn
      character: the box of its control points, metres.
    height_m: the cap height the text was set at.
  """
  strokes: tuple
  boxes: tuple
  height_m: float


def _line_glyphs(line, glyphs):
  """(glyph or None for a space, x of its origin) along one line, cap heights."""
  placed, x = [], 0.0
  for char in line:
    glyph = glyphs.get(char)
    placed.append((glyph, x))
    x += glyph.advance if glyph else _SPACE_ADVANCE
  return placed


def _ink_extent(placed):
  """(x_min, x_max) of a line's ink in cap heights, or None for a blank line."""
  spans = [(x + g.bounds()[0][0], x + g.bounds()[1][0]) for g, x in placed if g]
  if not spans:
    return None
  return min(s[0] for s in spans), max(s[1] for s in spans)


def layout_text(text, area=None, height_m=None, max_height_m=_DEFAULT_MAX_HEIGHT_M):
  """Lays out text as strokes in the writing area.

  Lines (split at "\\n") are centred horizontally; the block is centred
  vertically in the usable part of the area. By default the text gets the
  largest cap height up to `max_height_m` at which every line fits.

  Args:
    text: the text; must contain at least one non-whitespace character.
    area: the `WritingArea`; the course brief's by default.
    height_m: fixed cap height in metres, or None to fit automatically.
    max_height_m: largest cap height when fitting automatically.

  Returns:
    A `Layout`.

  Raises:
    ValueError: for empty text, characters no glyph source holds, a
      non-positive height, or text that does not fit at `height_m`.
  """
  area = area or WritingArea()
  if not isinstance(text, str) or not text.strip():
    raise ValueError(f"text must be a non-empty string with something to write, got {text!r}")
  if height_m is not None and not height_m > 0:
    raise ValueError(f"height_m must be positive, got {height_m}")
  glyphs = glyphs_lib.glyphs_for(text)

  lines = [_line_glyphs(line, glyphs) for line in text.split("\n")]
  extents = [_ink_extent(line) for line in lines]
  inked = [e for e in extents if e]
  widest = max(e[1] - e[0] for e in inked)
  lows = [min(g.bounds()[0][1] for g, _ in line if g) - row * _LINE_PITCH
          for row, line in enumerate(lines) if _ink_extent(line)]
  highs = [max(g.bounds()[1][1] for g, _ in line if g) - row * _LINE_PITCH
           for row, line in enumerate(lines) if _ink_extent(line)]
  top, bottom = max(highs), min(lows)

  x0, y0, x1, y1 = area.usable()
  fit = min((x1 - x0) / max(widest, 1e-9), (y1 - y0) / (top - bottom))
  if height_m is None:
    height_m = min(max_height_m, fit)
  elif height_m > fit * (1 + 1e-9):
    raise ValueError(
        f"text set at height_m={height_m:.4f} is {widest * height_m:.3f} m wide and "
        f"{(top - bottom) * height_m:.3f} m tall; the usable area is {x1 - x0:.3f} m by "
        f"{y1 - y0:.3f} m, so the largest height that fits is {fit:.4f} m")

  centre_y = (y0 + y1) / 2
  strokes, boxes, index = [], [], 0
  for row, (line, extent) in enumerate(zip(lines, extents)):
    if extent:
      baseline = centre_y - (top + bottom) / 2 * height_m - row * _LINE_PITCH * height_m
      left = (x0 + x1) / 2 - (extent[1] - extent[0]) / 2 * height_m - extent[0] * height_m
      for glyph, x in line:
        if glyph:
          origin = np.array([left + x * height_m, baseline])
          for stroke in glyph.strokes:
            segments = tuple(origin + s * height_m for s in stroke)
            strokes.append(Stroke(segments=segments, char=glyph.char, char_index=index))
          lo, hi = glyph.bounds()
          boxes.append((glyph.char, index, origin + lo * height_m, origin + hi * height_m))
        index += 1
    else:
      index += len(line)
    index += 1  # the newline
  return Layout(strokes=tuple(strokes), boxes=tuple(boxes), height_m=float(height_m))
