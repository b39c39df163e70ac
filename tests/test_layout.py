"""Text to strokes on the writing area."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest

from robowriter_dmc import geometry
from robowriter_dmc import layout
from robowriter_dmc.glyphs import grid

_AREA = layout.WritingArea()
_text = st.text(alphabet=grid.characters() + " ", min_size=1, max_size=40).filter(str.strip)


def _ink(result):
  return np.concatenate([geometry.sample_stroke(s.segments, 0.002) for s in result.strokes])


@given(_text)
def test_layout_stays_in_the_usable_area_and_is_deterministic(text):
  result = layout.layout_text(text)
  x0, y0, x1, y1 = _AREA.usable()
  ink = _ink(result)
  assert ink[:, 0].min() >= x0 - 1e-9 and ink[:, 0].max() <= x1 + 1e-9
  assert ink[:, 1].min() >= y0 - 1e-9 and ink[:, 1].max() <= y1 + 1e-9
  assert 0 < result.height_m <= 0.06
  again = layout.layout_text(text)
  for a, b in zip(result.strokes, again.strokes):
    for sa, sb in zip(a.segments, b.segments):
      np.testing.assert_array_equal(sa, sb)


@given(_text)
def test_neighbouring_characters_do_not_overlap(text):
  boxes = layout.layout_text(text).boxes
  for (_, _, _, right_edge), (_, _, next_low, _) in zip(boxes, boxes[1:]):
    assert right_edge[0] < next_low[0]


def test_a_short_line_is_centred_at_the_largest_height():
  result = layout.layout_text("Hello")
  ink = _ink(result)
  x0, y0, x1, y1 = _AREA.usable()
  assert result.height_m == pytest.approx(0.06)
  assert (ink[:, 0].min() + ink[:, 0].max()) / 2 == pytest.approx((x0 + x1) / 2, abs=1e-9)


def test_strokes_are_in_reading_order_with_their_characters():
  result = layout.layout_text("Li 李")
  chars = [s.char for s in result.strokes]
  assert chars == ["L"] * len([c for c in chars if c == "L"]) + ["i", "i"] + ["李"] * 7
  assert [s.char_index for s in result.strokes][-1] == 3


def test_lines_go_down_the_page():
  result = layout.layout_text("AB\nCD")
  by_char = {box[0]: box for box in result.boxes}
  assert by_char["C"][3][1] < by_char["A"][2][1]  # line 2 is below line 1


def test_long_text_shrinks_to_fit_the_width():
  result = layout.layout_text("W" * 60)
  x0, _, x1, _ = _AREA.usable()
  ink = _ink(result)
  assert result.height_m < 0.06
  assert ink[:, 0].max() - ink[:, 0].min() == pytest.approx(x1 - x0, rel=1e-6)


@pytest.mark.parametrize("text", ["", "   ", "\n"])
def test_empty_text_is_refused(text):
  with pytest.raises(ValueError, match="non-empty"):
    layout.layout_text(text)


def test_a_fixed_height_that_does_not_fit_says_what_would():
  with pytest.raises(ValueError, match="largest height that fits"):
    layout.layout_text("W" * 40, height_m=0.06)
