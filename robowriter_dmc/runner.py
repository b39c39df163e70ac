"""Running a writing episode fast: the built-in controller, no observations.

`env.step` builds every observation and the reward each step, which costs
more than the physics and the controller together. Exporting, grading and
benchmarks need only what the task records of the pen tip, so `run_episode`
calls what `composer.Environment.step` calls of the task and the physics, in
the same order, and skips the rest. The trajectory is the same, step for step
(tests/test_runner.py checks it).
"""

import dataclasses
import time

from dm_control.rl import control
import mujoco
import numpy as np
import tqdm

# How often (steps) to look for a physics warning, as Physics.step does each step.
_CHECK_EVERY = 500


def _stepper(physics):
  """One physics step, as `Physics.step()` takes it, without its per-step checks.

  dm_control's legacy step finishes the step (mj_step2) and then brings the
  position and velocity quantities up to date (mj_step1); other integrators
  and settings go through `physics.step` itself.
  """
  model, data = physics.model.ptr, physics.data.ptr
  if not getattr(physics, "legacy_step", False) or (
      model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4):
    return physics.step

  def step():
    mujoco.mj_step2(model, data)
    mujoco.mj_step1(model, data)
  return step


def _check(physics):
  """Raises dm_control's PhysicsError if MuJoCo warned of bad values."""
  warnings = physics.data.ptr.warning
  for kind in (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
               mujoco.mjtWarning.mjWARN_BADQPOS):
    if warnings[kind].number:
      raise control.PhysicsError(f"MuJoCo warned: {kind.name} at t = {physics.time():.3f} s")


@dataclasses.dataclass(frozen=True)
class Run:
  """What one fast run did.

  Attributes:
    steps: control steps taken.
    simulated_s: simulated time at the end, seconds.
    wall_s: wall-clock time of the stepping loop, seconds.
    terminated: True if the task ended it (back at the start pose), False
      if the time limit did.
  """
  steps: int
  simulated_s: float
  wall_s: float
  terminated: bool

  @property
  def real_time_factor(self):
    return self.simulated_s / self.wall_s if self.wall_s > 0 else float("inf")


def run_episode(env, progress=False, every_step=None, stride=1):
  """Resets a writing environment and runs it to its end with zero actions.

  Args:
    env: an environment from `robowriter_dmc.load`.
    progress: show a progress bar.
    every_step: optional function called with the environment after the
      reset and then every `stride` control steps (to take video frames).
    stride: steps between calls of `every_step`.

  Returns:
    A `Run`. The task's record (`env.task.tip_record()`, the ink, the
    report) then holds the episode.
  """
  env.reset()
  task, physics = env.task, env.physics
  random_state = env.random_state
  # pylint: disable-next=protected-access
  time_limit = getattr(env, "_time_limit", float("inf"))
  action = np.zeros(env.action_spec().shape)
  substeps = int(round(env.control_timestep() / physics.timestep()))
  total = int(np.ceil(task.plan.duration_s / env.control_timestep()))
  step = _stepper(physics)
  steps, terminated = 0, False
  if every_step:
    every_step(env)
  started = time.perf_counter()
  with tqdm.tqdm(total=total, unit="step", disable=not progress, leave=False,
                 mininterval=1.0) as bar:
    while True:
      task.before_step(physics, action, random_state)
      for _ in range(substeps):
        task.before_substep(physics, action, random_state)
        step()
        task.after_substep(physics, random_state)
      task.after_step(physics, random_state)
      steps += 1
      if every_step and steps % stride == 0:
        every_step(env)
      if steps % _CHECK_EVERY == 0:
        _check(physics)
        if progress:
          bar.update(_CHECK_EVERY)
      if task.should_terminate_episode(physics):
        terminated = True
        break
      if physics.time() >= time_limit:
        break
  wall = time.perf_counter() - started
  _check(physics)
  return Run(steps=steps, simulated_s=float(physics.time()), wall_s=wall, terminated=terminated)
