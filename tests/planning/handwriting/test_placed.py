"""A recorded hand placed on the writing area: sized, the right way up, in its own order."""

import numpy as np
import pytest

from robowriter_dmc.planning import handwriting
from robowriter_dmc.planning import layout
from robowriter_dmc.planning.handwriting import placed
from tests import inkmls


def _vertices(stroke):
  return np.array([s[0] for s in stroke.segments] + [stroke.segments[-1][-1]])


def test_the_hand_is_as_large_as_fits_the_right_way_up_in_its_recorded_order():
  hand = placed.place(handwriting.read(inkmls.TWO_LINES))
  x0, y0, x1, y1 = layout.WritingArea().usable()
  upper, lower = (_vertices(s) for s in hand.layout.strokes)
  # 20 mm by 10 mm, twice as wide as tall: the usable area's height binds.
  assert hand.placement.height_m == pytest.approx(y1 - y0)
  assert hand.placement.width_m == pytest.approx(2 * (y1 - y0)) and 2 * (y1 - y0) < x1 - x0
  # The first trace (InkML's y = 0, the top of the page) is the higher one.
  assert upper[0, 1] > lower[0, 1] and upper[0, 0] < upper[-1, 0]
  assert [s.char_index for s in hand.layout.strokes] == [0, 1]
  assert hand.layout.boxes == () and hand.dots == 0
  assert hand.timed_strokes == hand.pressed_strokes == 2


def test_each_stroke_keeps_its_times_from_its_start_and_its_force_at_its_vertices():
  hand = placed.place(handwriting.read(inkmls.TWO_LINES), height_m=0.03)
  for stroke, trace in zip(hand.layout.strokes, inkmls.TWO_LINES_TRACES):
    np.testing.assert_allclose(stroke.time_s, trace[:, 2] - trace[0, 2], atol=1e-5)  # 6 digits
    np.testing.assert_allclose(stroke.force, trace[:, 3])
    np.testing.assert_allclose(np.ptp(_vertices(stroke)[:, 0]), 0.06)  # 20 mm, 3 times as large


def test_repeated_points_single_points_and_times_that_stand_still_are_left_out():
  document = inkmls.inkml([[[0, 0, 1, 0.5], [0, 0, 1.1, 0.6], [5, 0, 1.2, 0.7]],  # a repeat
                           [[3, 3, 2, 0.5]],  # a dot
                           [[0, 5, 3, 0.5], [5, 5, 3, 0.5]]])  # times that do not advance
  hand = placed.place(handwriting.read(document))
  first, still = hand.layout.strokes
  assert hand.dots == 1 and len(first.segments) == 1
  np.testing.assert_allclose(first.time_s, [0.0, 0.2])
  np.testing.assert_allclose(first.force, [0.5, 0.7])
  assert still.time_s is None and still.force is not None
  assert hand.timed_strokes == 1


def test_a_hand_of_dots_or_a_size_that_does_not_fit_is_a_value_error():
  with pytest.raises(ValueError, match="each a single point: there is nothing to write"):
    placed.place(handwriting.read(inkmls.inkml([[[0, 0, 0, 1]], [[1, 1, 1, 1]]])))
  with pytest.raises(ValueError, match="the largest height that fits"):
    placed.place(handwriting.read(inkmls.TWO_LINES), height_m=0.4)
