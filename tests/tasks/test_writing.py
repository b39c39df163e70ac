"""Each task runs to its end; the brief's requirements, checked from the simulated tip."""

import functools

import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import plan as plan_lib
from robowriter_dmc import report
from robowriter_dmc.entities import ur5e

_CASES = {
    "plane_name": ("plane_name", {}),
    "plane_text": ("plane_text", {}),
    "sphere_name": ("sphere_name", {}),
    "sphere_text": ("sphere_text", {}),
    "sphere_text_convex": ("sphere_text", {"convex": True}),
}
_TIME_LIMIT_S = 300.0


@functools.lru_cache(maxsize=None)
def _finished(case):
  """Runs one case to its end once; returns (env, last timestep, steps)."""
  task_name, kwargs = _CASES[case]
  env = robowriter_dmc.load(task_name, task_kwargs=dict(kwargs, time_limit=_TIME_LIMIT_S))
  timestep, steps = env.reset(), 0
  while not timestep.last():
    timestep = env.step(env.action_spec().generate_value())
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
  np.testing.assert_allclose(record["joint_pos"][-1], ur5e.START_POSE, atol=2e-3)
  assert np.abs(record["joint_vel"][-1]).max() < 5e-3
  assert record["time"][-1] < 0.8 * _TIME_LIMIT_S
  assert timestep.observation["progress"][0] == 1.0


def test_ink_stays_in_the_area_away_from_the_base(finished):
  env, _, _ = finished
  ink = np.concatenate(env.task.ink_polylines())
  assert env.task.area.contains(ink[:, :2]).all()
  assert np.linalg.norm(ink[:, :2], axis=1).min() >= 0.2


def test_the_pen_is_on_the_surface_and_vertical_while_writing(finished):
  env, _, _ = finished
  record = env.task.tip_record()
  down = record["pen_down"] > 0.5
  assert down.sum() > 1000
  assert np.abs(record["surface_distance"][down]).max() < 5e-4
  axis_error_deg = np.degrees(np.arccos(np.clip(-record["pen_axis"][down, 2], -1, 1)))
  assert axis_error_deg.max() < 1.0


def test_the_tip_follows_the_planned_line(finished):
  env, _, _ = finished
  figures = report.evaluate(env.task)
  assert figures["pen_down_line_error_max_mm"] < 1.0
  assert figures["pen_down_line_error_rms_mm"] < 0.3


def test_pen_up_travel_is_at_the_lift_height(finished):
  env, _, _ = finished
  record, moves = env.task.tip_record(), env.task.plan.moves
  travel = np.array([isinstance(moves[int(k)], plan_lib.PathMove) and not moves[int(k)].pen_down
                     and np.ptp(moves[int(k)].points[:, 2]) < 0.02 and len(moves[int(k)].points) > 20
                     for k in record["move"]])
  assert travel.sum() > 1000
  tip = record["tip"][travel]
  height = tip[:, 2] - env.task.surface.project(tip[:, :2])[:, 2]
  np.testing.assert_allclose(height, 0.05, atol=1e-3)
  if "plane" in env.task.__class__.__name__.lower() or env.task.surface.__class__.__name__ == "Plane":
    np.testing.assert_allclose(tip[:, 2], 0.15, atol=1e-3)


def test_every_planned_stroke_is_inked_once_and_whole(finished):
  env, _, _ = finished
  ink, planned = env.task.ink_polylines(), env.task.plan_polylines()
  assert len(ink) == len(planned)
  figures = report.evaluate(env.task)
  # Ink also runs the last millimetre of each descent and the first of each lift.
  assert figures["planned_length_m"] < figures["ink_length_m"] < figures["planned_length_m"] + \
      len(planned) * 0.0025


def test_the_fixed_content_is_written_inside_the_brief_time():
  env, _, _ = _finished("plane_name")
  assert env.task.text == "李昂\nLi Ang\n2025531120"
  assert env.task.tip_record()["time"][-1] < 180.0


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
  timestep, again = env.reset(), []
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
