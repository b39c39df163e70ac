"""The external mode: a policy's joint velocities move the arm; actions are checked and clipped."""

import functools

from dm_control.utils import rewards
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies
from robowriter_dmc.grading import report
from robowriter_dmc.tasks import actions

_JOINTS = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]


@functools.lru_cache(maxsize=None)
def _written(task_name, controller, policy_name=None, pen_kwargs=()):
  """One episode of "Hi": the built-in mode, or the external mode under a named policy."""
  env = robowriter_dmc.load(task_name, task_kwargs={"text": "Hi", "controller": controller,
                                                    **dict(pen_kwargs)})
  policy = getattr(policies, policy_name)(env) if policy_name else None
  run = runner.run_episode(env, policy)
  return env, run, report.evaluate(env.task, wall_time_s=run.wall_s)


def test_the_external_action_is_joint_velocities_bounded_at_the_ur5e_limit():
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "controller": "external"})
  spec = env.action_spec()
  assert spec.shape == (6,) and spec.name.split("\t") == _JOINTS
  np.testing.assert_array_equal(spec.minimum, np.full(6, -np.pi))
  np.testing.assert_array_equal(spec.maximum, np.full(6, np.pi))
  assert env.task.controller == "external"


@pytest.mark.parametrize("task_name", ["plane_text", "sphere_text"])
def test_the_builtin_policy_writes_what_the_builtin_mode_writes(task_name):
  builtin_env, _, _ = _written(task_name, "builtin")
  external_env, run, figures = _written(task_name, "external", "builtin")
  assert run.terminated and run.fault is None
  ours, theirs = external_env.task.ink_polylines(), builtin_env.task.ink_polylines()
  assert len(ours) == len(theirs) == len(external_env.task.plan_polylines())
  for a, b in zip(ours, theirs):
    assert report.distance_to_polylines(a, [b]).max() < 5e-4
    assert report.distance_to_polylines(b, [a]).max() < 5e-4
  assert figures.pen_down_line_error_max_mm < 1.0
  # The same numbers reach the servos, so the same trajectory, bit for bit.
  np.testing.assert_array_equal(external_env.task.tip_record()["tip"],
                                builtin_env.task.tip_record()["tip"])


def test_the_builtin_policy_asked_twice_a_step_writes_the_same_bit_for_bit():
  # The controller feeds the torque of the plan's acceleration a step before (docs/ik.md): a
  # policy that asks it twice in a step (to look before it acts) must not shift that memory.
  builtin_env, _, _ = _written("plane_text", "builtin")
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "controller": "external"})
  builtin = policies.builtin(env)

  def twice(timestep):
    first = builtin(timestep)
    np.testing.assert_array_equal(builtin(timestep), first)
    return first
  runner.run_episode(env, twice)
  np.testing.assert_array_equal(env.task.tip_record()["tip"], builtin_env.task.tip_record()["tip"])
  runner.run_episode(env, builtin)  # a second episode on it: the memory starts afresh
  np.testing.assert_array_equal(env.task.tip_record()["tip"], builtin_env.task.tip_record()["tip"])


@pytest.mark.parametrize("pen_kwargs", [(("pen", "brush"),), (("contact", True),)])
def test_the_builtin_policy_presses_the_brush_and_holds_the_force_too(pen_kwargs):
  builtin_task = _written("plane_text", "builtin", None, pen_kwargs)[0].task
  external_task = _written("plane_text", "external", "builtin", pen_kwargs)[0].task
  ours, theirs = external_task.tip_record(), builtin_task.tip_record()
  assert ours["ink_width"].max() > 0
  for field in ("tip", "ink_width", "press", "pen_force"):
    np.testing.assert_array_equal(ours[field], theirs[field], err_msg=field)


def test_the_jacobian_transpose_baseline_writes_but_worse():
  _, _, builtin = _written("plane_text", "builtin")
  env, run, figures = _written("plane_text", "external", "jacobian_transpose")
  assert run.terminated and run.fault is None  # back at the start pose, nothing broken
  assert figures.ink_polylines >= figures.planned_strokes  # it writes every stroke
  assert figures.pen_down_line_error_rms_mm < 3.0
  assert figures.pen_down_line_error_rms_mm > 10 * builtin.pen_down_line_error_rms_mm
  assert env.task.controller == "external"


def test_zero_joint_velocities_hold_the_arm_still_and_write_nothing():
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "controller": "external"})
  timestep, steps, rewards = env.reset(), 0, []
  while not timestep.last():
    timestep = env.step(np.zeros(env.action_spec().shape))
    rewards.append(timestep.reward)
    steps += 1
  # Still at the start pose when the plan is over: the episode ends there, with no ink.
  assert abs(steps - env.task.plan.duration_s / 0.002) <= 1 + 1e-6  # (the plan's sum of floats)
  assert np.abs(timestep.observation["joint_vel"]).max() < 1e-3
  assert not env.task.ink_polylines() and np.mean(rewards) < 0.2


def test_the_observed_target_velocity_is_the_target_positions_rate():
  env = robowriter_dmc.load("sphere_text", task_kwargs={"text": "Hi", "controller": "external"})
  policy = policies.builtin(env)
  timestep = env.reset()
  positions, velocities, down = [], [], []
  for _ in range(3000):
    timestep = env.step(policy(timestep))
    positions.append(timestep.observation["pen_target_pos"])
    velocities.append(timestep.observation["pen_target_vel"])
    down.append(timestep.observation["pen_down"][0])
  positions, velocities = np.array(positions), np.array(velocities)
  rate = np.diff(positions, axis=0) / 0.002
  mean = (velocities[1:] + velocities[:-1]) / 2
  assert np.abs(rate - mean).max() < 0.02  # m/s, across joint moves and strokes alike
  assert np.abs(velocities).max() > 0.2 and max(down) == 1.0


def test_the_reward_is_one_on_target_and_falls_off_the_line():
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "controller": "external"})
  policy = policies.builtin(env)
  timestep, rewards, writing = env.reset(), [], []
  for _ in range(2000):
    timestep = env.step(policy(timestep))
    rewards.append(timestep.reward)
    writing.append(timestep.observation["pen_down"][0] == 1.0)
  assert all(isinstance(r, float) and 0.0 <= r <= 1.0 for r in rewards)
  assert sum(writing) > 100
  assert min(np.array(rewards)[writing]) > 0.99  # writing within a millimetre
  held = []
  for _ in range(500):  # hold still while the plan moves on: the target runs away
    held.append(env.step(np.zeros(6)).reward)
  assert held[0] > 0.99 and min(held) < 0.1


@pytest.mark.parametrize("action,words", [
    (np.zeros(5), ["shape (6,)", "(5,)"]),
    (np.zeros((6, 1)), ["shape (6,)", "(6, 1)"]),
    ("fast", ["6 real numbers", "'fast'", "shoulder_pan"]),
    (np.full(6, 1 + 1j), ["6 real numbers"]),
    (None, ["6 real numbers", "None"]),
    (np.array([0, 0, np.nan, 0, 0, 0]), ["finite", "elbow"]),
    (np.array([0, 0, 0, 0, np.inf, 0]), ["finite", "wrist_2"]),
])
@pytest.mark.parametrize("controller", ["builtin", "external"])
def test_a_bad_action_is_a_value_error_and_changes_nothing(controller, action, words):
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "controller": controller})
  env.reset()
  env.step(np.zeros(6))
  before = env.physics.get_state().copy()
  with pytest.raises(ValueError) as error:
    env.step(action)
  for word in words:
    assert word in str(error.value)
  np.testing.assert_array_equal(env.physics.get_state(), before)
  assert env.step(np.zeros(6)).mid()  # and it steps on


@pytest.mark.parametrize("controller,limit", [("builtin", 0.05), ("external", np.pi)])
def test_actions_past_the_bounds_are_clipped_to_them(controller, limit):
  def trajectory(action):
    env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "controller": controller})
    env.reset()
    return np.array([env.step(action).observation["joint_pos"] for _ in range(50)])
  past = np.array([100.0, -100.0, 7.0, -7.0, 1e9, -1e9])
  np.testing.assert_array_equal(trajectory(past), trajectory(np.sign(past) * limit))
  # Integer arrays are numbers too.
  np.testing.assert_array_equal(trajectory(np.zeros(6, dtype=int)), trajectory(np.zeros(6)))


def test_a_policy_is_found_by_name(tmp_path):
  assert policies.load_policy("robowriter_dmc.control.policies:builtin") is policies.builtin
  student = tmp_path / "student.py"
  student.write_text("import numpy as np\n\ndef make(env):\n  return lambda t: np.zeros(6)\n")
  assert policies.load_policy(f"{student}:make").__name__ == "make"
  for spec, words in [("nocolon", "module:function"), ("no.such.module:f", "does not import"),
                      (f"{student}:absent", "no function 'absent'"),
                      (str(tmp_path / "missing.py") + ":f", "does not import")]:
    with pytest.raises(ValueError, match=words):
      policies.load_policy(spec)
  broken = tmp_path / "broken.py"
  broken.write_text("raise RuntimeError('half-finished')\n")
  with pytest.raises(ValueError, match="half-finished"):
    policies.load_policy(f"{broken}:make")
  with pytest.raises(ValueError, match="external"):
    policies.builtin(robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"}))


def test_the_reward_is_dm_controls_tolerance_with_a_1_mm_bound_and_a_5_mm_margin():
  for distance in (0.0, 5e-4, 1e-3, 1.5e-3, 3e-3, 6e-3, 1e-2, 0.1):
    expected = rewards.tolerance(distance, bounds=(0.0, 1e-3), margin=5e-3)
    assert actions.tracking_reward(distance) == pytest.approx(float(expected), rel=1e-12, abs=1e-15)
  assert actions.tracking_reward(6e-3) == pytest.approx(0.1)


def test_the_runners_zeros_pass_as_they_are_and_cannot_be_changed():
  spec = actions.action_spec(False, [f"joint_{k}" for k in range(6)])
  assert actions.checked(actions.ZEROS, spec) is actions.ZEROS
  with pytest.raises(ValueError, match="read-only"):
    actions.ZEROS[0] = 1.0
  policys_own = np.zeros(6)  # any other array is checked, however it began
  policys_own[2] = np.nan
  with pytest.raises(ValueError, match="finite"):
    actions.checked(policys_own, spec)
