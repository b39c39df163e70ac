"""The brush: the width-from-depth law, planned depths along a stroke, and a brush task's ink."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.grading import checks
from robowriter_dmc.planning import brush
from robowriter_dmc.planning import surfaces


@given(st.floats(-0.01, 0.02), st.floats(-0.01, 0.02))
def test_the_width_grows_with_the_depth_between_tip_and_belly(a, b):
  low, high = sorted((a, b))
  w_low, w_high = brush.width_from_depth(low), brush.width_from_depth(high)
  assert brush.WIDTH_TIP_M <= w_low <= w_high <= brush.WIDTH_BELLY_M
  if 0 <= low and low + 1e-6 < high <= brush.DEPTH_BELLY_M:
    assert w_high > w_low


def test_the_law_at_its_ends():
  assert brush.width_from_depth(0.0) == pytest.approx(0.001)
  assert brush.width_from_depth(-0.0005) == pytest.approx(0.001)  # touching, not pressed
  assert brush.width_from_depth(brush.DEPTH_BELLY_M) == pytest.approx(0.006)
  assert brush.width_from_depth(0.02) == pytest.approx(0.006)


def _straight(length_m=0.03, step_m=0.0005):
  x = np.arange(0, length_m + 1e-12, step_m)
  return np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])


def test_a_stroke_presses_at_its_start_and_lifts_to_its_tail():
  profile = brush.BrushProfile()
  points = _straight()
  depth = profile.depths(points, np.full(len(points), 0.05), top_speed_mps=0.3)
  assert depth[0] == pytest.approx(profile.press_m - profile.fast_lift_m * 0.05 / 0.3, rel=0.01)
  middle = len(depth) // 3
  assert depth[0] > depth[middle] > depth[-1]
  assert depth[-1] == pytest.approx(profile.tail_m, abs=2e-4)
  assert (np.diff(depth[-int(0.3 * len(depth)):]) <= 1e-12).all()  # the tail only rises


def test_fast_straights_press_less_and_slow_turns_more():
  profile = brush.BrushProfile()
  points = _straight()
  slow = profile.depths(points, np.full(len(points), 0.03), 0.3)
  fast = profile.depths(points, np.full(len(points), 0.3), 0.3)
  assert (fast <= slow).all() and fast[len(points) // 3] < slow[len(points) // 3]
  # An L: a sharp turn halfway, passed slowly.
  leg = _straight(0.02)
  corner = np.concatenate([leg, leg[-1] + leg[1:, [1, 0, 2]]])
  depth = profile.depths(corner, np.full(len(corner), 0.03), 0.3)
  straight = profile.depths(_straight(0.04), np.full(len(corner), 0.03), 0.3)
  turn = len(leg) - 1
  assert depth[turn] > straight[turn] + 0.5 * profile.turn_m


def test_a_recorded_force_presses_the_brush_and_a_stroke_without_one_is_nominal():
  profile = brush.BrushProfile()
  assert profile.pressed(np.array([0.0, 0.5, 1.0, 1.5])).tolist() == pytest.approx(
      [profile.light_m, (profile.light_m + profile.heavy_m) / 2, profile.heavy_m,
       profile.heavy_m])
  assert brush.width_from_depth(profile.pressed(np.array([1.0])))[0] == brush.WIDTH_BELLY_M
  plane = surfaces.Plane(0.1)
  stroke = _straight() + [0.0, 0.3, 0.1]
  position = np.concatenate([stroke, stroke + [0.05, 0.0, 0.0]])
  velocity = np.tile([0.05, 0.0, 0.0], (len(position), 1))
  pen_down = np.ones(len(position), bool)
  pen_down[len(stroke) - 1:len(stroke) + 1] = False  # two strokes
  force = np.concatenate([np.linspace(0.2, 0.9, len(stroke)), np.full(len(stroke), np.nan)])
  pressed = brush.tick_depths(position, velocity, pen_down, plane, force=force)
  nominal = brush.tick_depths(position, velocity, pen_down, plane)
  first, second = slice(0, len(stroke) - 1), slice(len(stroke) + 1, None)
  np.testing.assert_allclose(pressed[first], profile.pressed(force[first]))
  np.testing.assert_array_equal(pressed[second], nominal[second])  # no force: Dun and Ti
  assert not np.allclose(pressed[first], nominal[first])


def test_a_brush_task_writes_thick_and_thin_from_the_depth_it_reached():
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(text="Hi", pen="brush"))
  runner.run_episode(env)
  task = env.task
  widths, polylines = task.ink_widths(), task.ink_polylines()
  assert len(widths) == len(polylines) == 5
  assert all(w.shape == (len(p),) for w, p in zip(widths, polylines))
  every = np.concatenate(widths)
  assert every.min() < 0.0015 and every.max() > 0.005  # hairlines and full presses
  # Honest: the width is the law at the depth the simulated tip reached.
  record = task.tip_record()
  inked = record["ink_width"] > 0
  np.testing.assert_allclose(record["ink_width"][inked],
                             brush.width_from_depth(-record["surface_distance"][inked]))
  np.testing.assert_allclose(np.concatenate(polylines)[:, 2], 0.1, atol=1e-9)  # on the paper
  result = {c.name: c for c in checks.check_episode(task, "plane_text")}
  assert all(c.passed for c in result.values()), [c for c in result.values() if not c.passed]


def test_a_brush_with_contact_is_refused():
  with pytest.raises(ValueError, match="brush"):
    robowriter_dmc.load("plane_text", task_kwargs=dict(pen="brush", contact=True))
