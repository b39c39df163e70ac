"""Reading the ink back: a clean picture of it, and Tesseract's reading of that picture.

A grader (or a test) can ask whether what the robot wrote says what it was
told to write. The picture is the ink seen from straight above, black on
white, with strokes drawn as wide as a felt pen would make them at that
letter size; Tesseract (the `tesseract` program, English and simplified
Chinese models) reads it.

Tesseract's reading of centre-line writing changes with the picture's scale
(a 5 read as an S at one size, right at the next), so `read_ink` reads the
ink at several scales and takes the reading they agree on, each scale's vote
weighted by Tesseract's own confidence in what it read.
"""

import collections
import os
import shutil
import subprocess
import tempfile

from matplotlib import collections as collections_lib
from matplotlib import figure as figure_lib
from matplotlib.backends import backend_agg
import numpy as np

from robowriter_dmc.rendering import paper

# Stroke width as a fraction of the cap height, and the scales (capital height
# in pixels) read: Tesseract does best with capitals 40-64 pixels tall.
_PEN_WIDTH_PER_CAP = 0.11
_PIXELS_PER_CAP = 48
_VOTING_SCALES = (40, 44, 48, 52, 56, 60, 64)
_BORDER_CAPS = 1.0
_LANGUAGES = "eng+chi_sim"


def ink_image(polylines, cap_height_m, pixels_per_cap=_PIXELS_PER_CAP, widths=None):
  """(H, W) uint8 picture of the ink seen from above: black strokes on white.

  Args:
    polylines: inked polylines, (N, 3) or (N, 2) arrays (x, y used), metres.
    cap_height_m: the text's cap height, which sets the scale and pen width.
    pixels_per_cap: how many pixels tall a capital is in the picture.
    widths: the ink's widths along each polyline ((N,) arrays, m), as a
      task's `ink_widths()`; None draws a felt pen's even line.
  """
  points = np.concatenate([p[:, :2] for p in polylines])
  low = points.min(axis=0) - _BORDER_CAPS * cap_height_m
  high = points.max(axis=0) + _BORDER_CAPS * cap_height_m
  size_px = (high - low) * pixels_per_cap / cap_height_m
  figure = figure_lib.Figure(figsize=(size_px[0] / 100, size_px[1] / 100), dpi=100)
  canvas = backend_agg.FigureCanvasAgg(figure)
  axes = figure.add_axes((0, 0, 1, 1))
  axes.set_axis_off()
  if widths is None:
    width_pt = _PEN_WIDTH_PER_CAP * pixels_per_cap * 72 / 100
    for polyline in polylines:
      axes.plot(polyline[:, 0], polyline[:, 1], color="black", lw=width_pt,
                solid_capstyle="round", solid_joinstyle="round")
  else:  # as wide as the ink is: metres to points at this scale
    pieces, piece_widths = paper.ink_pieces(polylines, widths)
    axes.add_collection(collections_lib.LineCollection(
        pieces, colors="black", linewidths=piece_widths * pixels_per_cap / cap_height_m * 0.72,
        capstyle="round", joinstyle="round"))
  axes.set_xlim(low[0], high[0])
  axes.set_ylim(low[1], high[1])
  canvas.draw()
  return np.asarray(canvas.buffer_rgba())[:, :, 0].copy()


def available():
  """Whether the `tesseract` program is installed."""
  return shutil.which("tesseract") is not None


def read(image, languages=_LANGUAGES, page_segmentation=6):
  """Tesseract's reading of a picture of text.

  Args:
    image: (H, W) or (H, W, 3) uint8 array.
    languages: Tesseract language models, e.g. "eng" or "eng+chi_sim".
    page_segmentation: Tesseract's --psm (6: one uniform block of text).

  Returns:
    The text read, lines joined with "\\n", stripped.

  Raises:
    RuntimeError: if Tesseract is not installed or fails.
  """
  return _read_with_confidence(image, languages, page_segmentation)[0]


def _read_with_confidence(image, languages=_LANGUAGES, page_segmentation=6):
  """(the text Tesseract reads, its mean confidence over the words read, 0-100).

  One run writes both: the text as `tesseract` prints it, and its table of
  words with their confidences.
  """
  import imageio.v3 as iio
  if not available():
    raise RuntimeError("reading the ink needs Tesseract: apt-get install tesseract-ocr "
                       "tesseract-ocr-eng tesseract-ocr-chi-sim (or make setup)")
  encoded = iio.imwrite("<bytes>", np.asarray(image), extension=".png")
  with tempfile.TemporaryDirectory() as folder:
    base = os.path.join(folder, "read")
    result = subprocess.run(["tesseract", "stdin", base, "-l", languages, "--psm",
                             str(page_segmentation), "txt", "tsv"], input=encoded,
                            capture_output=True, check=False)
    if result.returncode != 0:
      raise RuntimeError(f"tesseract failed: {result.stderr.decode(errors='replace').strip()}")
    with open(base + ".txt", encoding="utf-8") as text_file:
      text = text_file.read().strip()
    with open(base + ".tsv", encoding="utf-8") as table_file:
      rows = [line.split("\t") for line in table_file.read().splitlines()[1:]]
  # A word's row has its text in the last column and a confidence of 0-100 (-1: not a word).
  confidences = [float(row[10]) for row in rows
                 if len(row) == 12 and row[11].strip() and float(row[10]) >= 0]
  return text, (float(np.mean(confidences)) if confidences else 0.0)


def read_ink(polylines, cap_height_m, languages=_LANGUAGES, widths=None):
  """What Tesseract reads in the ink: the reading the scales agree on, weighted by confidence.

  Each scale's reading counts with Tesseract's mean confidence in its words:
  where it cannot read a glyph at a scale (Chinese at capitals 52 pixels and
  taller, for one) it reads something else at each, with little confidence,
  and those cannot outvote a reading it makes, confidently, at fewer scales.

  Args:
    polylines: inked polylines, (N, 3) or (N, 2) arrays, metres.
    cap_height_m: the text's cap height.
    languages: Tesseract language models.
    widths: the ink's widths, as for `ink_image`.

  Returns:
    The text read, with its lines joined by "\n".
  """
  votes = collections.defaultdict(float)  # reading -> its confidence summed over the scales
  for scale in _VOTING_SCALES:
    text, confidence = _read_with_confidence(
        ink_image(polylines, cap_height_m, scale, widths), languages)
    votes[text] += confidence
  # Ties go to the reading seen first, at the smaller scale.
  return max(votes, key=votes.get)


def edit_distance(a, b):
  """The Levenshtein distance between two strings: the fewest insertions, deletions and
  substitutions that make one the other (a reading's errors against its text)."""
  row = np.arange(len(b) + 1)
  for i, char in enumerate(a, 1):
    previous, row = row, row.copy()
    row[0] = i
    for j, other in enumerate(b, 1):
      row[j] = min(previous[j] + 1, row[j - 1] + 1, previous[j - 1] + (char != other))
  return int(row[-1])
