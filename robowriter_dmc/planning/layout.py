"""Text to strokes on the writing area: sizes, lines and centring.

The layout is flat and in metres, in the robot base frame's x-y plane. The
plane and the sphere tasks share it; a `Surface` then lifts it into space.
"""

import dataclasses
from typing import Optional
import unicodedata

import numpy as np

from robowriter_dmc.planning import glyphs as glyphs_lib

# Glyph units are cap heights (see `Glyph`): lines are this far apart.
_LINE_PITCH = 1.8
_DEFAULT_MAX_HEIGHT_M = 0.06
# The smallest cap height written: below it a pen's line (and the plan's
# 0.5 mm sampling) blurs the letters, and a long text would plan for hours.
MIN_HEIGHT_M = 0.005
# Halvings of the search for the largest height of wrapped text: 1e-12 of it.
_BISECTIONS = 40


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

  def clip(self, bounds):
    """(x_min, y_min, x_max, y_max) of `bounds` within the usable part, metres, or None if
    they do not meet: where a prop's label seen from above is in the arm's reach."""
    usable = self.usable()
    clipped = (max(bounds[0], usable[0]), max(bounds[1], usable[1]),
               min(bounds[2], usable[2]), min(bounds[3], usable[3]))
    return clipped if clipped[0] < clipped[2] and clipped[1] < clipped[3] else None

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
    char: the character the stroke belongs to ("" in a drawing).
    char_index: that character's index in the text (a drawing's: the
      stroke's place in its order).
    time_s: a recorded stroke's (len(segments) + 1,) times at its vertices
      (the first point of each straight segment, then the last's end),
      seconds from the stroke's start; None if it has none (`timing`
      "recorded" replays them).
    force: the recorded pen force, 0 to 1, at the same vertices; None if
      it has none (a brush presses by it).
  """
  segments: tuple
  char: str
  char_index: int
  time_s: Optional[np.ndarray] = None
  force: Optional[np.ndarray] = None


@dataclasses.dataclass(frozen=True)
class CharBox:
  """Where one drawn character went.

  Attributes:
    char: the character.
    char_index: its index in the text.
    line: the line it is on, from 0 at the top.
    low, high: (x, y) corners of the box of its control points, metres.
  """
  char: str
  char_index: int
  line: int
  low: np.ndarray
  high: np.ndarray


@dataclasses.dataclass(frozen=True)
class Layout:
  """Strokes in writing order, with each character's box.

  Attributes:
    strokes: `Stroke`s, characters in reading order and each character's
      strokes in the font's stroke order.
    boxes: a `CharBox` per drawn character, in reading order.
    height_m: the cap height the text was set at.
  """
  strokes: tuple
  boxes: tuple
  height_m: float


@dataclasses.dataclass(frozen=True)
class _Line:
  """One line set in cap heights from x = 0: (glyph, x, char_index) per drawn character."""
  placed: tuple

  @property
  def inked(self):
    return bool(self.placed)

  def extent(self, axis):
    """(low, high) of the line's ink boxes along x (0) or y (1), cap heights."""
    lows = [x * (axis == 0) + g.bounds()[0][axis] for g, x, _ in self.placed]
    highs = [x * (axis == 0) + g.bounds()[1][axis] for g, x, _ in self.placed]
    return min(lows), max(highs)

  @property
  def width(self):
    return np.subtract(*self.extent(0)[::-1]) if self.placed else 0.0


def _set(chars, glyphs, space):
  """Sets (char, index) pairs side by side at their advances."""
  placed, x = [], 0.0
  for char, index in chars:
    glyph = glyphs.get(char)
    if glyph:
      placed.append((glyph, x, index))
    x += glyph.advance if glyph else space
  return _Line(tuple(placed))


def _words(chars):
  """Splits (char, index) pairs at spaces into words (lists of pairs)."""
  words, current = [], []
  for pair in chars:
    if pair[0].isspace():
      if current:
        words.append(current)
      current = []
    else:
      current.append(pair)
  return words + [current] if current else words


def _wrap(words, glyphs, space, width):
  """Greedy line breaking: as many words on each line as fit in `width` (cap heights)."""
  lines, current, right, line_low = [], [], 0.0, 0.0
  for word in words:
    piece = _set(word, glyphs, space)
    advance = sum(glyphs[c].advance for c, _ in word)
    low, high = piece.extent(0)
    if current:
      start = right + space
      if start + high - line_low > width:
        lines.append(current)
        current, right = [], 0.0
    if not current:
      current, line_low, right = list(word), low, advance
    else:
      current += [(" ", -1)] + word
      right = start + advance
  return lines + [current]


def _lines(text, glyphs, space, wrap_width):
  """The text's lines: one per paragraph, or broken at spaces to `wrap_width` (cap heights)."""
  lines, index = [], 0
  for paragraph in text.split("\n"):
    chars = [(c, index + i) for i, c in enumerate(paragraph)]
    index += len(paragraph) + 1
    words = _words(chars)
    if wrap_width is None or not words:
      lines.append(_set(chars, glyphs, space))
    else:
      lines.extend(_set(line, glyphs, space) for line in _wrap(words, glyphs, space, wrap_width))
  return lines


def _block(lines):
  """(widest line, top, bottom) of a block of lines, cap heights, baseline of line 0 at 0."""
  inked = [(row, line) for row, line in enumerate(lines) if line.inked]
  top = max(line.extent(1)[1] - row * _LINE_PITCH for row, line in inked)
  bottom = min(line.extent(1)[0] - row * _LINE_PITCH for row, line in inked)
  return max(line.width for _, line in inked), top, bottom


def _fits(lines, height_m, width_m, room_m):
  widest, top, bottom = _block(lines)
  return (widest * height_m <= width_m * (1 + 1e-9)
          and (top - bottom) * height_m <= room_m * (1 + 1e-9))


def _largest_height(text, glyphs, space, wrap, width_m, room_m, max_height_m):
  """The largest cap height up to `max_height_m` at which the text fits (wrapped if asked)."""
  if not wrap:
    widest, top, bottom = _block(_lines(text, glyphs, space, None))
    return min(max_height_m, width_m / max(widest, 1e-9), room_m / max(top - bottom, 1e-9))
  def fits(h):
    return _fits(_lines(text, glyphs, space, width_m / h), h, width_m, room_m)
  if fits(max_height_m):
    return max_height_m
  # Wrapped text fits at every height below one that fits: bisect.
  low = _largest_height(text, glyphs, space, False, width_m, room_m, max_height_m)
  high = max_height_m
  for _ in range(_BISECTIONS):
    middle = (low + high) / 2
    low, high = (middle, high) if fits(middle) else (low, middle)
  return low


def layout_text(text, area=None, height_m=None, max_height_m=_DEFAULT_MAX_HEIGHT_M, font=None,
                wrap=False):
  """Lays out text as strokes in the writing area.

  A text with combining marks typed apart from their letters (e + U+0301,
  as some systems store names) is composed first (NFC, to é): characters
  are those of the composed text.

  Lines (split at "\\n", and with `wrap` at spaces) are centred
  horizontally; the block is centred vertically in the usable part of the
  area. Characters sit side by side at their glyphs' advance widths. By
  default the text gets the largest cap height up to `max_height_m` at which
  it fits.

  Args:
    text: the text; must contain at least one non-whitespace character.
    area: the `WritingArea`; the course brief's by default.
    height_m: fixed cap height in metres, or None to fit automatically.
    max_height_m: largest cap height when fitting automatically.
    font: the Latin font, see `glyphs.font_names()`; the default if None.
    wrap: break lines at spaces to fit the area's width.

  Returns:
    A `Layout`.

  Raises:
    ValueError: for empty text, an unknown font, characters no glyph source
      holds, a non-positive height, or text that does not fit at `height_m`.
  """
  area = area or WritingArea()
  if not isinstance(text, str) or not text.strip():
    raise ValueError(f"text must be a non-empty string with something to write, got {text!r}")
  if height_m is not None and not height_m > 0:
    raise ValueError(f"height_m must be positive, got {height_m}")
  if any(unicodedata.combining(c) for c in text):
    text = unicodedata.normalize("NFC", text)
  glyphs = glyphs_lib.glyphs_for(text, font)
  space = glyphs_lib.space_advance(font)
  x0, y0, x1, y1 = area.usable()
  width_m, room_m = x1 - x0, y1 - y0

  if height_m is None:
    height_m = _largest_height(text, glyphs, space, wrap, width_m, room_m, max_height_m)
    if height_m < MIN_HEIGHT_M:
      raise ValueError(
          f"the text ({len(text)} characters) fits the area only at a cap height of "
          f"{1e3 * height_m:.2f} mm, below the smallest written, {1e3 * MIN_HEIGHT_M:.0f} mm; "
          "write less" + ("" if wrap else ", or pass wrap=True to break its lines"))
  elif height_m < MIN_HEIGHT_M:
    raise ValueError(f"height_m={height_m} is below the smallest cap height written, "
                     f"{MIN_HEIGHT_M} m")
  lines = _lines(text, glyphs, space, width_m / height_m if wrap else None)
  if not _fits(lines, height_m, width_m, room_m):
    widest, top, bottom = _block(lines)
    fit = _largest_height(text, glyphs, space, wrap, width_m, room_m, np.inf)
    raise ValueError(
        f"text set at height_m={height_m:.4f} is {widest * height_m:.3f} m wide and "
        f"{(top - bottom) * height_m:.3f} m tall; the usable area is {width_m:.3f} m by "
        f"{room_m:.3f} m ({max(0.0, widest * height_m - width_m):.3f} m too wide, "
        f"{max(0.0, (top - bottom) * height_m - room_m):.3f} m too tall), so the largest "
        f"height that fits is {fit:.4f} m" + ("" if wrap else "; or pass wrap=True"))

  _, top, bottom = _block(lines)
  top_baseline = (y0 + y1) / 2 - (top + bottom) / 2 * height_m
  strokes, boxes = [], []
  for row, line in enumerate(lines):
    if not line.inked:
      continue  # a blank line keeps its row
    low, high = line.extent(0)
    left = (x0 + x1) / 2 - (low + high) / 2 * height_m
    baseline = top_baseline - row * _LINE_PITCH * height_m
    for glyph, x, index in line.placed:
      origin = np.array([left + x * height_m, baseline])
      for stroke in glyph.strokes:
        segments = tuple(origin + s * height_m for s in stroke)
        strokes.append(Stroke(segments=segments, char=glyph.char, char_index=index))
      lo, hi = glyph.bounds()
      boxes.append(CharBox(glyph.char, index, row, origin + lo * height_m, origin + hi * height_m))
  return Layout(strokes=tuple(strokes), boxes=tuple(boxes), height_m=float(height_m))
