"""Faults: a policy that would break a real arm ends the episode cleanly, and the next one works."""

import logging

import mujoco
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import ik
from robowriter_dmc import policies
from robowriter_dmc import runner
from robowriter_dmc.grading import report
from robowriter_dmc.tasks import faults


def _external(task_name="plane_text", **kwargs):
  return robowriter_dmc.load(task_name, task_kwargs=dict(text="Hi", controller="external",
                                                         **kwargs))


def _builtin_then(env, action_when_down):
  """The built-in policy until the pen is down, then `action_when_down(env, timestep)`."""
  builtin = policies.builtin(env)

  def policy(timestep):
    if timestep.observation["pen_down"][0] and env.physics.time() > 2.0:
      return action_when_down(env, timestep)
    return builtin(timestep)
  return policy


def _run(env, policy, max_steps=20000):
  timestep, steps = env.reset(), 0
  while not timestep.last() and steps < max_steps:
    timestep = env.step(policy(timestep))
    steps += 1
  return timestep


def _press_down(env, timestep):
  """Joint velocities that drive the tip straight down at 0.2 m/s."""
  _, jac_pos, _, _ = env.task.kinematics.at(timestep.observation["joint_pos"])
  return np.linalg.pinv(jac_pos) @ np.array([0.0, 0.0, -0.2])


@pytest.mark.parametrize("task_name", ["plane_text", "sphere_text"])
def test_driving_the_pen_through_the_surface_ends_the_episode(task_name):
  env = _external(task_name)
  timestep = _run(env, _builtin_then(env, _press_down))
  fault = env.task.fault
  assert timestep.last() and timestep.discount == 0.0
  assert fault.kind == "pen_through_surface" and "mm into the surface" in fault.detail
  record = env.task.tip_record()
  assert record["surface_distance"][-1] < -faults.PEN_DEPTH_LIMIT_M  # where it really was
  assert report.evaluate(env.task)["fault"] == str(fault)
  # The next episode starts clean and writes.
  run = runner.run_episode(env, policies.builtin(env))
  assert run.terminated and run.fault is None and env.task.fault is None
  assert len(env.task.ink_polylines()) == len(env.task.plan_polylines())


def test_diverging_physics_ends_the_episode_without_a_warning_storm(caplog):
  env = _external()

  def blow_up(env_, timestep):
    env_.physics.data.qvel[:] = 1e12  # what no action can do: the student's code reaches in
    return np.zeros(6)
  with caplog.at_level(logging.WARNING):
    timestep = _run(env, _builtin_then(env, blow_up))
  assert timestep.last() and env.task.fault.kind == "physics_diverged"
  assert len([r for r in caplog.records if r.levelno >= logging.WARNING]) <= 3
  assert env.reset().first() and env.task.fault is None
  assert env.step(np.zeros(6)).mid()


def _watch_at(env, joint_pos):
  """The task's FaultWatch after putting the arm at `joint_pos`: its check, 10 steps in."""
  env.reset()
  physics = env.physics
  physics.data.qpos[:6] = joint_pos
  mujoco.mj_forward(physics.model.ptr, physics.data.ptr)
  watch = env.task._watch  # pylint: disable=protected-access
  result = None
  for _ in range(10):  # the geometric checks run every 10 steps; the tip said far away
    result = watch.check(physics.data.ptr, 1.0, np.zeros(3)) or result
  return result


def test_a_link_in_the_desk_is_a_fault():
  lowered = ik.REST_POSE.copy()
  lowered[1] = -0.9  # the shoulder lowered until the pen's barrel is in the desk
  fault = _watch_at(_external(), lowered)
  assert fault.kind == "arm_hit_surface" and "into the surface" in fault.detail
  assert _watch_at(_external(), ik.REST_POSE) is None


def test_the_arm_into_itself_is_a_fault():
  folded = np.array([-1.757, -0.395, 2.961, -1.92, -0.695, 0.087])  # wrist 1 into the base
  fault = _watch_at(_external(), folded)
  assert fault.kind == "self_collision"
  assert "wrist_1_housing" in fault.detail and "base_housing" in fault.detail


def test_the_built_in_controller_never_faults_on_the_default_content():
  for task_name in ("plane_name", "sphere_name"):
    env = robowriter_dmc.load(task_name)
    run = runner.run_episode(env)
    assert run.terminated and run.fault is None, run.fault
