"""Real contact: the sprung nib touches paper or sphere, the force is held, ink comes from it."""

import functools

import mujoco
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import force
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import report
from robowriter_dmc.tasks import tools


@functools.lru_cache(maxsize=None)
def _finished(task_name, offset=None):
  kwargs = dict(text="Hi", contact=True)
  if offset is not None:
    kwargs["surface_offset"] = offset
  env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  runner.run_episode(env)
  return env


def _writing_force(env):
  record = env.task.tip_record()
  return record["pen_force"][record["pen_down"] > 0.5]


@pytest.mark.parametrize("task_name", ["plane_text", "sphere_text"])
def test_it_holds_the_force_and_meets_the_brief(task_name):
  env = _finished(task_name)
  result = {c.name: c for c in checks.check_episode(env.task, task_name)}
  assert "pen_force" in result
  assert all(c.passed for c in result.values()), [c for c in result.values() if not c.passed]
  pen_force = _writing_force(env)
  # Every writing sample within 30 % of the 1 N setpoint, the worst case included.
  assert 0.7 < pen_force.min() and pen_force.max() < 1.3, (pen_force.min(), pen_force.max())
  assert abs(pen_force.mean() - 1.0) < 0.05
  assert report.evaluate(env.task).ink_coverage > 0.98


@pytest.mark.parametrize("task_name", ["plane_text", "sphere_text"])
def test_ink_comes_from_the_contact_force(task_name):
  env = _finished(task_name)
  record = env.task.tip_record()
  touching = record["pen_force"] > force.TOUCH_FORCE_N
  inked = record["ink_width"] > 0
  assert inked.any() and not (inked & ~touching).any()
  assert (touching & ~inked).sum() <= 0.01 * touching.sum()  # only off the sheet
  # Pressed, the nib has slid into the pen by about the force over the spring's stiffness.
  assert np.median(record["press"][inked]) == pytest.approx(1.0 / 200.0, rel=0.2)


def test_the_sphere_is_touched_where_it_lies_and_nowhere_else():
  env = _finished("sphere_text", (0.0, 0.0, 0.008, 0.0))
  assert report.evaluate(env.task).ink_coverage >= 0.98
  record = env.task.tip_record()
  touching = record["pen_force"] > force.TOUCH_FORCE_N
  # Only the nib's end on the sphere where it lies: within the contact's give of its surface.
  assert np.abs(record["surface_distance"][touching]).max() < 1.5e-3


def test_the_spheres_patch_waits_parked_until_the_nib_comes_near():
  env = robowriter_dmc.load("sphere_text", task_kwargs=dict(text="Hi", contact=True))

  def patch():
    return env.physics.named.data.mocap_pos["sphere_cap_patch"]

  for _ in range(2):  # a reset after the episode's end parks it again
    env.reset()
    assert patch()[2] < -1.0  # out of every reach (not at the model's origin)
    while patch()[2] < -1.0:
      env.step(np.zeros(env.action_spec().shape))
    # It came up under the nib as the nib came within its reach of the sphere.
    record = env.task.tip_record()
    assert np.hypot(*(patch()[:2] - record["tip"][-1, :2])) < 1e-9
    assert abs(record["surface_distance"][-1]) < 0.01 < abs(record["surface_distance"][-2])
    runner.run_episode(env)  # to its end, the nib far above the cap again


def test_under_the_nib_the_spheres_patch_lies_on_the_sphere():
  env = robowriter_dmc.load("sphere_text", task_kwargs=dict(text="Hi", contact=True))
  env.reset()
  named, sphere = env.physics.named.data, env.task.surface
  sags, laid = [], set()
  for _ in range(2500):  # the approach and the first strokes
    env.step(np.zeros(env.action_spec().shape))
    top = named.mocap_pos["sphere_cap_patch"]
    if top[2] < -1.0:
      continue
    normal = np.empty(9)
    mujoco.mju_quat2Mat(normal, named.mocap_quat["sphere_cap_patch"])
    under = sphere.project_point(*env.task.tip_record()["tip"][-1, :2])
    sags.append(abs(np.dot(normal[2::3], under - top)))  # the patch's face from the sphere
    laid.add(tuple(top))
  # Laid again as the nib writes, never lying more than a micrometre off the sphere.
  assert len(sags) > 500 and 50 < len(laid) < len(sags) / 2
  assert max(sags) < 1.01e-6, max(sags)


@pytest.mark.parametrize("dz_m", [0.01, -0.01])
def test_force_feedback_finds_a_sheet_that_is_higher_or_lower(dz_m):
  env = _finished("plane_text", (0.0, 0.0, dz_m, 0.0))
  figures = report.evaluate(env.task)
  assert figures.ink_coverage >= 0.98, figures
  assert env.task.fault is None
  assert abs(np.median(_writing_force(env)) - 1.0) < 0.1
  # Found (10 mm low: the first stroke seeks and presses on), the force stays in its band.
  assert 0.7 <= figures.steady_pen_force_min_n <= figures.steady_pen_force_max_n <= 1.3
  # The brief's requirements hold: the first stroke starts on the paper, not in the air.
  failed = [c for c in checks.check_episode(env.task, "plane_text") if not c.passed]
  assert not failed, failed


@pytest.mark.parametrize("dz_m", [0.0, 0.01, -0.01])
def test_a_stroke_starts_once_the_nib_touches(dz_m):
  env = _finished("plane_text", None if dz_m == 0.0 else (0.0, 0.0, dz_m, 0.0))
  waited_s = env.physics.time() - env.task.plan_time_s
  if dz_m < 0:  # the clock waited at the first stroke's start while the nib sought the sheet
    assert 0.01 < waited_s < 0.1
  else:  # touched on the way down: the clock never waited
    assert waited_s == 0.0
  record = env.task.tip_record()
  starts = np.flatnonzero(np.diff(record["pen_down"].astype(int)) == 1) + 1
  assert len(starts) > 1
  assert (record["pen_force"][starts] > force.TOUCH_FORCE_N).all()


def test_a_sheet_out_of_the_seeks_reach_is_not_waited_for():
  # 20 mm low, past the 15 mm the correction may learn: the first stroke waits
  # while the seek goes on, and the others start on time, so the episode ends.
  env = _finished("plane_text", (0.0, 0.0, -0.02, 0.0))
  waited = env.physics.time() - env.task.plan_time_s  # the longest wait, the module's
  assert 0.0 < waited <= tools._HOLD_MAX_S + 1e-9  # noqa: SLF001
  result = {c.name: c.passed for c in checks.check_episode(env.task, "plane_text")}
  assert result["finished"] and result["end_pose"]
  assert not result["pen_force"]  # the report says what went wrong: it wrote with no force


def test_the_observation_is_the_simulated_force():
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(text="Hi", contact=True))
  timestep = env.reset()
  seen = []
  while not timestep.last():
    timestep = env.step(np.zeros(env.action_spec().shape))
    seen.append(float(timestep.observation["pen_force"][0]))
  np.testing.assert_allclose(seen, env.task.tip_record()["pen_force"])
  assert max(seen) > 0.5


def test_the_force_is_the_one_the_step_applied():
  # The hooks driven as the runner drives them, with MuJoCo's step split in its two
  # halves, to read the contacts' forces where they are solved: before the next
  # contacts are found. Read after the step, they were the arena's leftovers at
  # times (0.5 % of the steps: garbage at a touch, no force in mid-stroke).
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(text="Hi", contact=True))
  env.reset()
  task, physics = env.task, env.physics
  model, data = physics.model.ptr, physics.data.ptr
  nib = int(physics.bind(task.pen.nib_geom).element_id)
  wrench, solved = np.zeros(6), []
  while not task.should_terminate_episode(physics):
    task.before_step(physics, np.zeros(6), None)
    mujoco.mj_step2(model, data)
    force_n = 0.0
    for i, pair in enumerate(data.contact.geom.tolist()):
      if nib in pair:
        mujoco.mj_contactForce(model, data, i, wrench)
        force_n += wrench[0]
    solved.append(force_n)
    mujoco.mj_step1(model, data)
    task.after_step(physics, None)
  recorded = task.tip_record()["pen_force"]
  assert max(solved) > 0.5
  np.testing.assert_allclose(recorded, solved, rtol=0, atol=1e-9)


@pytest.mark.parametrize("kwargs, message", [
    (dict(contact="yes"), "contact"),
    (dict(contact=True, pen_force=5.0), "pen_force"),
    (dict(pen_force=1.0), "contact=True"),
])
def test_bad_contact_settings_are_refused(kwargs, message):
  with pytest.raises(ValueError, match=message):
    robowriter_dmc.load("plane_text", task_kwargs=kwargs)
