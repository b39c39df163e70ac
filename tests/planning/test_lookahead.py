"""Look-ahead speed profiles: caps, the two passes, the smoothed time law."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.planning import surfaces

_STEP = 0.0005


def _line(length):
  return geometry.resample(np.array([[0.0, 0.0, 0.0], [length, 0.0, 0.0]]), _STEP)


def _arc(radius, angle):
  theta = np.linspace(0, angle, int(radius * angle / _STEP) + 1)
  return np.column_stack([radius * np.sin(theta), radius * (1 - np.cos(theta)), 0 * theta])


def test_a_straight_line_is_capped_by_the_speed_limit_only():
  caps = lookahead.speed_caps(_line(0.05), 0.3, 3.0, 1e-4, 0.003)
  assert caps[0] == caps[-1] == 0.0
  np.testing.assert_allclose(caps[1:-1], 0.3)


def test_a_curve_is_capped_by_its_curvature():
  radius = 0.01
  caps = lookahead.speed_caps(_arc(radius, np.pi), 1.0, 2.0, 1e-4, 0.003)
  middle = caps[len(caps) // 2]
  assert middle == pytest.approx(np.sqrt(2.0 * radius), rel=0.02)  # v^2 / r = a


def test_a_sharp_corner_gets_the_junction_deviation_speed():
  corner = geometry.join_polylines([_line(0.02), _line(0.02)[:, [1, 0, 2]] + [0.02, 0, 0]])
  caps = lookahead.speed_caps(corner, 1.0, 2.0, 1e-4, 0.003)
  at_corner = caps[np.argmin(np.linalg.norm(corner - [0.02, 0, 0], axis=1))]
  half = np.sin(np.pi / 4)  # a right angle
  assert at_corner == pytest.approx(np.sqrt(2.0 * 1e-4 * half / (1 - half)), rel=1e-6)


@given(st.lists(st.floats(0.0, 1.0), min_size=3, max_size=60), st.floats(0.1, 5.0))
def test_the_passes_respect_caps_and_acceleration(caps, accel):
  arc = np.linspace(0.0, 0.001 * len(caps), len(caps))
  caps = np.array(caps)
  caps[[0, -1]] = 0.0
  speed = lookahead.forward_backward(arc, caps, accel)
  assert np.all(speed <= caps + 1e-12)
  assert np.all(np.abs(np.diff(speed**2)) <= 2 * accel * np.diff(arc) + 1e-12)


def test_a_line_takes_the_trapezoid_time_plus_the_smoothing():
  path = _line(0.1)
  arc = geometry.cumulative_length(path)
  caps = lookahead.speed_caps(path, 0.3, 3.0, 1e-4, 0.003)
  law = lookahead.time_law(arc, lookahead.forward_backward(arc, caps, 3.0), 0.02)
  trapezoid = 0.1 / 0.3 + 0.3 / 3.0
  assert law.duration_s == pytest.approx(trapezoid + 2 * 0.02, abs=0.01)
  assert law.at(0.0) == (0.0, 0.0)
  assert law.at(law.duration_s)[0] == pytest.approx(0.1) and law.at(law.duration_s)[1] == 0.0


@pytest.mark.parametrize("smoothing_s", [0.01, 0.03])
def test_the_smoothed_law_has_continuous_acceleration_and_bounded_jerk(smoothing_s):
  path = geometry.join_polylines([_line(0.03), _arc(0.01, np.pi / 2) + [0.03, 0, 0]])
  arc = geometry.cumulative_length(path)
  caps = lookahead.speed_caps(path, 0.3, 3.0, 1e-4, 0.003)
  law = lookahead.time_law(arc, lookahead.forward_backward(arc, caps, 3.0), smoothing_s)
  accel = np.diff(law.speed) / law.clock_s
  assert np.abs(accel).max() <= 3.0 * 1.05
  jerk = np.diff(accel) / law.clock_s
  assert np.abs(jerk).max() <= 2 * 3.0 / smoothing_s * 1.1
  assert np.all(np.diff(law.s) >= 0) and law.s[-1] == pytest.approx(arc[-1])
  # Speed stays under the caps of where the pen is (within what smoothing adds).
  cap_here = np.interp(law.s, arc, caps)
  assert np.all(law.speed <= cap_here + 3.0 * smoothing_s)


@pytest.mark.parametrize("pen_down", [True, False])
def test_the_smoothed_law_keeps_under_the_joints_cap(pen_down):
  # A 2 mm stretch where the arm's joints allow only 3 cm/s, in a line the pen may otherwise
  # take at full speed: the smoothing, which averages the speed over 40 ms, alone would carry
  # the pen into it faster.
  def joint_rates(points):  # one joint, 1 rad/m along the line, and 1/0.03 of it in the stretch
    along = geometry.cumulative_length(points)
    rates = np.zeros((len(points), 6))
    rates[:, 0] = np.where(np.abs(along - 0.2) < 0.001, 1.0 / 0.03, 1.0)
    return rates

  timing = lookahead.BlendedTiming(joint_rates=joint_rates, joint_speed_radps=1.0,
                                   travel_joint_speed_radps=1.0, joint_accel_radps2=1e9)
  ((path, law),) = timing.moves([_line(0.4)], pen_down=pen_down, step_m=_STEP)
  joint_caps = 1.0 / np.abs(joint_rates(path)[:, 0])
  cap_here = np.interp(law.s, geometry.cumulative_length(path), joint_caps)
  assert np.all(law.speed <= 1.01 * cap_here)
  # Only near the stretch: elsewhere the pen still reaches its own speed limit.
  assert law.speed.max() == pytest.approx(timing.pen_speed_mps if pen_down else
                                          timing.travel_speed_mps, rel=0.01)


@pytest.mark.parametrize("pen_down", [True, False])
def test_the_joints_acceleration_binds_the_profile(pen_down):
  # Along a straight line one joint turns 4 rad per metre and another bends with the path, at
  # 30 rad per metre squared: at 5 rad/s^2 the first lets the pen accelerate at 1.25 m/s^2 (the
  # pen's own limit is 3) and the second caps its speed where it bends fastest.
  def joint_rates(points):
    along = geometry.cumulative_length(points)
    rates = np.zeros((len(points), 6))
    rates[:, 0] = 4.0
    rates[:, 1] = 30.0 * (along - along[-1] / 2)
    return rates

  timing = lookahead.BlendedTiming(joint_rates=joint_rates, joint_accel_radps2=5.0)
  ((path, law),) = timing.moves([_line(0.1)], pen_down=pen_down, step_m=_STEP)
  planned = law.joint_accel
  assert planned.shape == (len(law.s), 6)
  assert np.abs(planned).max() <= 5.0 * 1.02
  # What the joints do, from the law and the rates: r d2s/dt2 + r' v^2.
  along = np.gradient(law.speed, law.clock_s)
  arc = geometry.cumulative_length(path)
  joint0 = 4.0 * along
  joint1 = 30.0 * (np.interp(law.s, arc, arc) - arc[-1] / 2) * along + 30.0 * law.speed**2
  assert np.abs(joint0).max() <= 5.0 * 1.02 and np.abs(joint1).max() <= 5.0 * 1.02
  # Within a tenth of the bang-bang time at 1.25 m/s^2 (the rest is the smoothing and the cap).
  assert law.duration_s < 1.1 * 2 * np.sqrt(0.1 / 1.25) + 4 * timing.smoothing_s
  # Without the arm's rates the same line takes the pen's own limits.
  ((_, free),) = lookahead.BlendedTiming().moves([_line(0.1)], pen_down=pen_down, step_m=_STEP)
  assert free.joint_accel is None and free.duration_s < law.duration_s


def test_a_smooth_stroke_keeps_moving_through_its_segment_joins():
  timing = lookahead.BlendedTiming()
  pieces = [_line(0.02), _arc(0.02, np.pi / 3) + [0.02, 0, 0]]
  ((path, law),) = timing.moves(pieces, pen_down=True, step_m=_STEP)
  join = np.argmin(np.linalg.norm(path - [0.02, 0, 0], axis=1))
  t = np.arange(0, law.duration_s, law.clock_s)
  s = np.array([law.at(ti)[0] for ti in t])
  at_join = np.argmin(np.abs(s - geometry.cumulative_length(path)[join]))
  speed_at_join = np.array([law.at(ti)[1] for ti in t])[at_join]
  assert speed_at_join > 0.1


def test_hops_are_rounded_and_keep_their_ends():
  up = geometry.resample(np.array([[0, 0, 0.1], [0, 0, 0.15]]), _STEP)
  across = geometry.resample(np.array([[0, 0, 0.15], [0.2, 0, 0.15]]), _STEP)
  down = geometry.resample(np.array([[0.2, 0, 0.15], [0.2, 0, 0.1]]), _STEP)
  path = geometry.round_corners([up, across, down], 0.05, _STEP)
  np.testing.assert_allclose(path[[0, -1]], [[0, 0, 0.1], [0.2, 0, 0.1]])
  assert path[:, 2].max() == pytest.approx(0.15)  # it does reach the travel height
  turns = lookahead.turning_angles(path)
  assert turns.max() < np.radians(2)  # no corner left
  # Leaves and lands vertically (within the first half millimetre's bend).
  for chord in (path[1] - path[0], path[-2] - path[-1]):
    assert np.degrees(np.arccos(chord[2] / np.linalg.norm(chord))) < 0.5


def test_bad_parameters_are_refused():
  with pytest.raises(ValueError, match="pen_speed_mps"):
    lookahead.BlendedTiming(pen_speed_mps=0.0)
  with pytest.raises(ValueError, match="travel_corner_m"):
    lookahead.BlendedTiming(travel_corner_m=-1.0)


def test_a_stretch_between_two_stops_crawls_instead_of_taking_forever():
  # Two adjacent zero speeds 0.2 mm apart: a tiny stroke between two sharp corners.
  arc = np.array([0.0, 0.001, 0.0012, 0.0022])
  speed = np.array([0.0, 0.0, 0.0, 0.0])
  law = lookahead.time_law(arc, speed, smoothing_s=0.02)
  assert law.duration_s < 1.0  # it was ds / 1e-9: days, and gigabytes of clock
  assert law.at(law.duration_s)[0] == pytest.approx(arc[-1])


def test_a_comma_at_the_smallest_height_plans_in_seconds():
  comma = layout_lib.layout_text(",", height_m=layout_lib.MIN_HEIGHT_M)
  moves = plan_lib.plan_strokes(comma, surfaces.Plane(0.1), lookahead.BlendedTiming())
  assert sum(m.duration_s for m in moves) < 5.0
