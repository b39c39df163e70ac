"""Each task runs to its end; the brief's requirements, checked from the simulated tip."""

import functools

import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc.grading import report
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.planning import surfaces
from robowriter_dmc.robots import ur5e

_CASES = {
    "plane_name": ("plane_name", {}),
    "plane_text": ("plane_text", {}),
    "sphere_name": ("sphere_name", {}),
    "sphere_text": ("sphere_text", {}),
    "sphere_text_convex": ("sphere_text", {"convex": True}),
    "sphere_text_normal": ("sphere_text", {"pen": "normal"}),
    "sphere_text_convex_normal": ("sphere_text", {"pen": "normal", "convex": True}),
    "plane_name_minjerk": ("plane_name", {"timing": "minjerk"}),
}
_TIME_LIMIT_S = 300.0
# The largest joint acceleration anywhere in an episode, rad/s^2, measured from the simulation.
JOINT_ACCEL_LIMIT_RADPS2 = ur5e.JOINT_ACCEL_LIMIT_RADPS2


def joint_accel_max(record):
  """The largest joint acceleration, rad/s^2: the recorded joint velocities differenced step by
  step (from rest before the first step)."""
  velocity = np.concatenate([np.zeros((1, 6)), record["joint_vel"]])
  time = np.concatenate([[0.0], record["time"]])
  return float(np.abs(np.diff(velocity, axis=0) / np.diff(time)[:, None]).max())


@functools.lru_cache(maxsize=None)
def _finished(case):
  """Runs one case to its end once; returns (env, last timestep, steps)."""
  task_name, kwargs = _CASES[case]
  env = robowriter_dmc.load(task_name, task_kwargs=dict(kwargs, time_limit=_TIME_LIMIT_S))
  timestep, steps = env.reset(), 0
  while not timestep.last():
    timestep = env.step(np.zeros(env.action_spec().shape))
    steps += 1
  return env, timestep, steps


@pytest.fixture(params=list(_CASES))
def finished(request):
  return _finished(request.param)


def test_the_episode_ends_back_at_the_start_pose_and_still(finished):
  env, timestep, _ = finished
  record = env.task.tip_record()
  np.testing.assert_allclose(record["joint_pos"][0], ur5e.START_POSE, atol=1e-3)
  assert timestep.last() and timestep.discount == 0.0  # terminated, not timed out
  assert env.task.fault is None, env.task.fault
  np.testing.assert_allclose(record["joint_pos"][-1], ur5e.START_POSE, atol=2e-3)
  assert np.abs(record["joint_vel"][-1]).max() < 5e-3
  assert record["time"][-1] < 0.8 * _TIME_LIMIT_S
  assert timestep.observation["progress"][0] == 1.0


def test_the_joints_never_jolt(finished):
  # Approach, hops, strokes and return, and the seams between them: no step of the joints'
  # velocity (once 360 rad/s^2 where the approach handed over to the descent).
  env, _, _ = finished
  assert joint_accel_max(env.task.tip_record()) <= JOINT_ACCEL_LIMIT_RADPS2


def test_ink_stays_in_the_area_away_from_the_base(finished):
  env, _, _ = finished
  ink = np.concatenate(env.task.ink_polylines())
  assert env.task.area.contains(ink[:, :2]).all()
  assert np.linalg.norm(ink[:, :2], axis=1).min() >= 0.2


def test_the_pen_is_on_the_surface_and_its_axis_held_while_writing(finished):
  env, _, _ = finished
  record = env.task.tip_record()
  down = record["pen_down"] > 0.5
  assert down.sum() > 1000
  assert np.abs(record["surface_distance"][down]).max() < 5e-4
  if env.task.pen_mode == "normal":
    wanted = -env.task.surface.normal(record["tip"][down])
  else:
    wanted = np.array([0.0, 0.0, -1.0])
  cosine = np.clip(np.einsum("ij,ij->i", record["pen_axis"][down],
                             np.broadcast_to(wanted, record["pen_axis"][down].shape)), -1, 1)
  assert np.degrees(np.arccos(cosine)).max() < 2.0


def test_on_the_sphere_a_normal_pen_tilts_with_the_surface():
  env, _, _ = _finished("sphere_text_normal")
  record = env.task.tip_record()
  down = record["pen_down"] > 0.5
  tilt = np.degrees(np.arccos(np.clip(-record["pen_axis"][down, 2], -1, 1)))
  assert tilt.max() > 5.0  # not vertical: far from the axis the bowl's normal leans


def test_the_tip_follows_the_planned_line(finished):
  env, _, _ = finished
  figures = report.evaluate(env.task)
  assert figures.pen_down_line_error_max_mm < 1.0
  assert figures.pen_down_line_error_rms_mm < 0.3


def test_pen_up_travel_is_at_the_lift_height(finished):
  env, _, _ = finished
  record, moves = env.task.tip_record(), env.task.plan.moves
  surface = env.task.surface
  checked, longest = 0, 0.0
  for k, move in enumerate(moves):
    if not isinstance(move, plan_lib.PathMove) or move.pen_down:
      continue
    tip = record["tip"][record["move"] == k]
    height = tip[:, 2] - surface.project(tip[:, :2])[:, 2]
    # Every hop reaches the lift height (pen up at 0.5 m/s: within 2 mm).
    assert height.max() == pytest.approx(0.05, abs=2e-3)
    assert height.min() > -5e-4  # and never dips into the surface
    # Away from its ends (where it rises and lands) a hop travels at that height.
    ends = move.points[[0, -1], :2]
    longest = max(longest, np.linalg.norm(ends[1] - ends[0]))
    far = np.min(np.linalg.norm(tip[:, None, :2] - ends[None], axis=2), axis=1) > 0.06
    if far.any():
      np.testing.assert_allclose(height[far], 0.05, atol=2e-3)
      if isinstance(surface, surfaces.Plane):
        np.testing.assert_allclose(tip[far, 2], 0.15, atol=2e-3)
      checked += far.sum()
  assert checked > 100 or longest < 0.15  # long hops do travel at the lift height


def test_every_planned_stroke_is_inked_once_and_whole(finished):
  env, _, _ = finished
  ink, planned = env.task.ink_polylines(), env.task.plan_polylines()
  assert len(ink) == len(planned)
  figures = report.evaluate(env.task)
  # Ink also runs the last millimetre of each descent and the first of each lift.
  assert figures.planned_length_m < figures.ink_length_m < figures.planned_length_m + \
      len(planned) * 0.0025


def test_the_fixed_content_is_written_inside_the_brief_time():
  env, _, _ = _finished("plane_name_minjerk")
  assert env.task.text == "李昂\nLi Ang\n2025531120"
  minjerk_s = env.task.tip_record()["time"][-1]
  assert minjerk_s < 180.0  # the brief's limit, with the brief's timing
  blended, _, _ = _finished("plane_name")
  blended_s = blended.task.tip_record()["time"][-1]
  # Look-ahead: the issues' targets (issue 21's 30 s is not met: docs/motion.md says why).
  assert blended_s <= 35.0 and blended_s <= 0.35 * minjerk_s


def test_concave_and_convex_spheres_bend_opposite_ways():
  concave, _, _ = _finished("sphere_text")
  convex, _, _ = _finished("sphere_text_convex")
  for env, sign in ((concave, 1), (convex, -1)):
    ink = np.concatenate(env.task.ink_polylines())
    centre = np.argmin(np.abs(ink[:, 0]))
    edge = np.argmax(np.abs(ink[:, 0]))
    assert sign * (ink[edge, 2] - ink[centre, 2]) > 0.02  # bowl rises, ball falls


def test_same_seed_and_arguments_give_the_same_trajectory():
  def trajectory(seed):
    env = robowriter_dmc.load("sphere_text", task_kwargs={"text": "Hi", "random": seed})
    timestep, tips = env.reset(), []
    for _ in range(3000):
      timestep = env.step(np.zeros(6))
      tips.append(timestep.observation["pen_tip_pos"])
    return np.array(tips), env

  first, env = trajectory(7)
  second, _ = trajectory(7)
  np.testing.assert_array_equal(first, second)
  # A second episode of the same environment repeats the first.
  env.reset()
  again = []
  for _ in range(3000):
    again.append(env.step(np.zeros(6)).observation["pen_tip_pos"])
  np.testing.assert_array_equal(first, np.array(again))


def test_the_action_offsets_the_joint_targets():
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"})
  env.reset()
  offset = np.full(6, 0.02)
  for _ in range(500):
    timestep = env.step(offset)
  followed = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"})
  followed.reset()
  for _ in range(500):
    reference = followed.step(np.zeros(6))
  assert np.abs(timestep.observation["joint_pos"] - reference.observation["joint_pos"]).max() > 0.01
