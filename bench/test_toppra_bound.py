"""Sanity checks of the TOPP-RA lower bound on simple paths (not part of `make test`).

    .venv/bin/python -m pytest bench/test_toppra_bound.py
"""

import numpy as np
import pytest

# pytest puts this folder on sys.path (it has no __init__.py), so the module
# beside this file imports by its own name.
import toppra_bound

_SPEED_MPS = 0.15
_ACCEL_MPS2 = 1.0
_STEP_M = 0.0005
_Z_M = 0.1


def _line(length_m, start=(0.4, 0.0)):
  """A straight polyline along x, sampled every 0.5 mm, with still joints."""
  count = int(round(length_m / _STEP_M)) + 1
  x = np.linspace(start[0], start[0] + length_m, count)
  return np.stack([x, np.full(count, start[1]), np.full(count, _Z_M)], axis=1)


def _still(points):
  return np.zeros((len(points), 6))


def _trapezoid_s(length_m, speed, accel):
  """Rest-to-rest minimum time under |v| <= speed, |a| <= accel on a straight line."""
  if length_m >= speed**2 / accel:
    return length_m / speed + speed / accel
  return 2.0 * np.sqrt(length_m / accel)


@pytest.mark.parametrize("length_m", [0.1, 0.01])  # cruising, and too short to reach v_max
def test_a_straight_line_takes_the_bang_coast_bang_time(length_m):
  points = _line(length_m)
  duration = toppra_bound.stroke_time_lower_bound(points, _still(points), _SPEED_MPS, _ACCEL_MPS2)
  assert duration == pytest.approx(_trapezoid_s(length_m, _SPEED_MPS, _ACCEL_MPS2), rel=0.01)


def test_a_tight_joint_speed_limit_slows_the_line_down():
  points = _line(0.1)
  joints = _still(points)
  joints[:, 0] = np.linspace(0.0, 0.5, len(points))  # 5 rad per metre of pen travel
  free = toppra_bound.stroke_time_lower_bound(points, joints, _SPEED_MPS, _ACCEL_MPS2, None)
  tight = toppra_bound.stroke_time_lower_bound(points, joints, _SPEED_MPS, _ACCEL_MPS2, 0.2)
  assert tight > free
  # 0.2 rad/s at 5 rad/m caps the pen at 0.04 m/s: a slower trapezoid.
  assert tight == pytest.approx(_trapezoid_s(0.1, 0.04, _ACCEL_MPS2), rel=0.01)


def test_a_sharp_corner_costs_time():
  leg = _line(0.05)
  up = leg[-1] + np.stack([np.zeros(100), np.linspace(_STEP_M, 0.05, 100), np.zeros(100)], axis=1)
  corner = np.concatenate([leg, up])
  straight = _line(0.1)
  assert toppra_bound.stroke_time_lower_bound(corner, _still(corner), _SPEED_MPS, _ACCEL_MPS2) > (
      toppra_bound.stroke_time_lower_bound(straight, _still(straight), _SPEED_MPS, _ACCEL_MPS2))


def _circle(radius_m, count=64):
  angle = np.linspace(0.0, 2.0 * np.pi, count)
  return np.stack([0.4 + radius_m * np.cos(angle), radius_m * np.sin(angle),
                   np.full(count, _Z_M)], axis=1)


def test_the_octagon_bound_is_tighter_than_the_box_and_keeps_closer_to_the_norm():
  points = _circle(0.005)
  box, box_profile = toppra_bound.stroke_time_lower_bound(
      points, _still(points), _SPEED_MPS, _ACCEL_MPS2, return_profile=True)
  octagon, octagon_profile = toppra_bound.stroke_time_lower_bound(
      points, _still(points), _SPEED_MPS, _ACCEL_MPS2, rotated_boxes=1, return_profile=True)
  assert octagon > box
  # The box lets the tip accelerate at up to sqrt(2) a_max diagonally; the octagon at 1.082 a_max.
  assert box_profile.tip_accel_max_mps2 <= np.sqrt(2.0) * _ACCEL_MPS2 * 1.01
  assert octagon_profile.tip_accel_max_mps2 <= 1.0824 * _ACCEL_MPS2 * 1.01
  # Each relaxation still caps the normal acceleration v^2 / r at its own largest |a|, so neither
  # goes round faster than at that speed.
  circumference = 2.0 * np.pi * 0.005
  assert box >= circumference / np.sqrt(np.sqrt(2.0) * _ACCEL_MPS2 * 0.005)
  assert octagon >= circumference / np.sqrt(1.0824 * _ACCEL_MPS2 * 0.005)


def test_the_extrapolated_time_is_below_each_grid_s_own():
  points = _circle(0.005)
  joints = _still(points)
  coarse = toppra_bound.stroke_time_lower_bound(points, joints, _SPEED_MPS, _ACCEL_MPS2,
                                                grid_per_sample=8, extrapolate=False)
  fine = toppra_bound.stroke_time_lower_bound(points, joints, _SPEED_MPS, _ACCEL_MPS2,
                                              grid_per_sample=16, extrapolate=False)
  extrapolated = toppra_bound.stroke_time_lower_bound(points, joints, _SPEED_MPS, _ACCEL_MPS2)
  assert extrapolated <= fine <= coarse


def test_a_path_s_bound_is_the_sum_of_its_strokes():
  strokes = [(p, _still(p)) for p in (_line(0.1), _line(0.01, start=(0.4, 0.05)))]
  total = toppra_bound.path_time_lower_bound(strokes, _SPEED_MPS, _ACCEL_MPS2)
  assert total == pytest.approx(sum(toppra_bound.stroke_time_lower_bound(p, q, _SPEED_MPS,
                                                                         _ACCEL_MPS2)
                                    for p, q in strokes))


def test_the_planned_strokes_get_joint_paths_that_keep_the_tip_on_them():
  strokes, env = toppra_bound.plan_joint_paths("plane_text", {"text": "o"}, return_env=True)
  kinematics = toppra_bound.pen_kinematics.PenKinematics(env.physics, env.task.arm.joints,
                                                         env.task.pen.tip_site).at
  assert len(strokes) == len(env.task.plan_polylines())
  assert toppra_bound.tip_error_max_m(kinematics, strokes) < 1e-4
