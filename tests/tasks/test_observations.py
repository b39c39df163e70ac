"""The observations env.step hands out: new arrays each step, as the task's state has them.

That they are composer's own, value for value, every step and after a reset,
in every mode and set up otherwise, is in tests/test_dm_control_compat.py
(it compares with a plain `composer.Environment`).
"""

import numpy as np

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.tasks import actions

_KWARGS = {"text": "Hi", "random": 0}


def test_each_steps_observations_are_new_arrays_of_their_own():
  env = robowriter_dmc.load("plane_text", task_kwargs=_KWARGS)
  timestep = env.reset()
  zeros = np.zeros(6)
  kept = []
  for _ in range(300):
    kept.append((timestep.observation, {k: v.copy() for k, v in timestep.observation.items()}))
    timestep = env.step(zeros)
  for observation, copied in kept:  # later steps changed none of them
    for key, value in observation.items():
      assert value.dtype == np.float64 and value.flags.writeable
      np.testing.assert_array_equal(value, copied[key], err_msg=key)
  # Writing into one changes nothing else: not the physics, the record, the next step's.
  qpos = env.physics.data.qpos.copy()
  for value in timestep.observation.values():
    value[:] = 123.0
  np.testing.assert_array_equal(env.physics.data.qpos, qpos)
  assert env.task.tip_record()["tip"].max() < 100.0
  assert all((v != 123.0).all() for v in env.step(zeros).observation.values())


def test_the_flat_observation_is_every_observation_in_their_names_order_each_step():
  flat = robowriter_dmc.load("plane_text", task_kwargs=_KWARGS,
                             environment_kwargs={"flat_observation": True})
  plain = robowriter_dmc.load("plane_text", task_kwargs=_KWARGS)
  a, b = flat.reset(), plain.reset()
  zeros = np.zeros(6)
  for _ in range(200):
    (vector,) = a.observation.values()
    np.testing.assert_array_equal(
        vector, np.concatenate([b.observation[k].ravel() for k in sorted(b.observation)]))
    assert vector.shape == flat.observation_spec()["observations"].shape
    a, b = flat.step(zeros), plain.step(zeros)


def test_the_observed_pen_axis_is_the_surfaces_normal_at_the_observed_target():
  """The task keeps the last target's axis (it is asked twice a step): still the target's own."""
  env = robowriter_dmc.load("sphere_text", task_kwargs=dict(_KWARGS, pen="normal"))
  timestep = env.reset()
  zeros = np.zeros(6)
  checked = 0
  while not timestep.last():
    timestep = env.step(zeros)
    if env.task.plan_sample.tip_pos is not None:  # a Cartesian move's target (not a joint move's)
      observation = timestep.observation
      expected = -env.task.surface.normal_at(observation["pen_target_pos"])
      assert observation["pen_target_axis"].tobytes() == expected.tobytes()
      checked += 1
  assert checked > 1000


def test_zeros_of_any_make_give_the_runners_trajectory_bit_for_bit():
  spec = actions.action_spec(False, [f"joint_{k}" for k in range(6)])
  assert actions.checked(np.zeros(6), spec) is actions.ZEROS  # nothing to add
  negative = -np.zeros(6)  # -0.0 each: checked, and added as they are
  assert actions.checked(negative, spec) is negative
  fast = robowriter_dmc.load("plane_text", task_kwargs=_KWARGS)
  runner.run_episode(fast)
  expected = fast.task.tip_record()
  for zeros in (np.zeros(6), negative, [0.0] * 6, np.zeros(6, np.float32)):
    env = robowriter_dmc.load("plane_text", task_kwargs=_KWARGS)
    timestep = env.reset()
    while not timestep.last():
      timestep = env.step(zeros)
    record = env.task.tip_record()
    for key, value in expected.items():
      assert record[key].tobytes() == value.tobytes(), (key, zeros)
