"""Running a writing episode to its end: the built-in controller fast, or any policy.

With the built-in controller and zero actions nobody reads the observations,
and building them (with the reward and the environment's own bookkeeping)
makes a step 1.2 to 1.3 times as long (bench/env_step.py). Exporting, grading and
benchmarks need only what the task records of the pen tip, so `run_episode`
then calls what `composer.Environment.step` calls of the task and the
physics, in the same order, and skips the rest. The trajectory is the same,
step for step (tests/test_runner.py checks it). With a policy it steps the
environment itself, since the policy reads the observations.
"""

import dataclasses
import time
from typing import Optional

from dm_control import composer
import numpy as np
import tqdm

from robowriter_dmc import dm_control_compat
from robowriter_dmc.tasks import actions
from robowriter_dmc.tasks import faults

# How often (steps) to update the progress bar.
_PROGRESS_EVERY = 500


@dataclasses.dataclass(frozen=True)
class Run:
  """What one fast run did.

  Attributes:
    steps: control steps taken.
    simulated_s: simulated time at the end, seconds.
    wall_s: wall-clock time of the stepping loop, seconds.
    terminated: True if the task ended it (back at the start pose, or a
      fault), False if the time limit did.
    fault: why the task ended it early (`str(env.task.fault)`), or None.
  """
  steps: int
  simulated_s: float
  wall_s: float
  terminated: bool
  fault: Optional[str] = None

  @property
  def real_time_factor(self):
    return self.simulated_s / self.wall_s if self.wall_s > 0 else float("inf")


def run_episode(env, policy=None, progress=False, every_step=None, stride=1):
  """Resets a writing environment and runs it to its end.

  Args:
    env: an environment from `robowriter_dmc.load`.
    policy: a function `timestep -> action` (for the external mode, e.g.
      `policies.builtin(env)`); or an object whose `action_for(physics)`
      gives each step's action from the physics (a policy in a process of
      its own, `grading.policy_process`, which reads no observations here:
      the loop is then the fast one); or None for zero actions, fast.
    progress: show a progress bar.
    every_step: optional function called with the environment after the
      reset and then every `stride` control steps (to take video frames).
    stride: steps between calls of `every_step`.

  Returns:
    A `Run`. The task's record (`env.task.tip_record()`, the ink, the
    report) then holds the episode.
  """
  total = int(np.ceil(env.task.plan.duration_s / env.control_timestep()))
  with tqdm.tqdm(total=total, unit="step", disable=not progress, leave=False,
                 mininterval=1.0) as bar:
    loop = _fast_loop if policy is None or hasattr(policy, "action_for") else _policy_loop
    steps, terminated, wall = loop(env, policy, bar, every_step, stride)
  fault = env.task.fault
  return Run(steps=steps, simulated_s=float(env.physics.time()), wall_s=wall,
             terminated=terminated, fault=None if fault is None else str(fault))


def step_without_observing(env, action):
  """One control step of `env` as `_fast_loop` takes it: the task's hooks and the physics only.

  The policy process steps its mirror of the graded environment so.
  """
  task, physics, random_state = env.task, env.physics, env.random_state
  step = dm_control_compat.unchecked_physics_step(physics)
  task.before_step(physics, action, random_state)
  for _ in range(int(round(env.control_timestep() / physics.timestep()))):
    task.before_substep(physics, action, random_state)
    step()
    task.after_substep(physics, random_state)
  task.after_step(physics, random_state)


class PolicyFault(Exception):
  """Raised by a policy to end its episode with a fault (see `faults.POLICY_FAULT_KINDS`).

  Attributes:
    kind: the fault's kind.
    detail: what happened, in words.
  """

  def __init__(self, kind, detail):
    super().__init__(f"{kind}: {detail}")
    self.kind, self.detail = kind, detail


def _policy_loop(env, policy, bar, every_step, stride):
  timestep = env.reset()
  if every_step:
    every_step(env)
  steps = 0
  started = time.perf_counter()
  while not timestep.last():
    try:
      action = policy(timestep)
    except PolicyFault as fault:
      env.task.end_episode(faults.Fault(fault.kind, float(env.physics.time()), fault.detail))
      break
    timestep = env.step(action)
    steps += 1
    if every_step and steps % stride == 0:
      every_step(env)
    if steps % _PROGRESS_EVERY == 0:
      bar.update(_PROGRESS_EVERY)
  wall = time.perf_counter() - started
  return steps, bool(env.task.should_terminate_episode(env.physics)), wall


def _fast_loop(env, policy, bar, every_step, stride):
  action_for = getattr(policy, "action_for", None)  # else zero actions
  env.reset()
  task, physics = env.task, env.physics
  random_state = env.random_state
  time_limit = dm_control_compat.time_limit_s(env)
  action = actions.ZEROS  # the tasks' (6,) zeros, read-only: their check passes them as they are
  substeps = int(round(env.control_timestep() / physics.timestep()))
  step = dm_control_compat.unchecked_physics_step(physics)
  # composer.Task's substep hooks do nothing: a task that keeps them is stepped without calls.
  substep_hooks = (type(task).before_substep is not composer.Task.before_substep
                   or type(task).after_substep is not composer.Task.after_substep)
  data = physics.data.ptr  # MuJoCo's own: `physics.time()` costs a microsecond a step more
  steps, terminated = 0, False
  if every_step:
    every_step(env)
  started = time.perf_counter()
  while True:
    if action_for is not None:
      try:
        action = action_for(physics)
      except PolicyFault as fault:
        task.end_episode(faults.Fault(fault.kind, float(data.time), fault.detail))
        terminated = True
        break
    task.before_step(physics, action, random_state)
    if substep_hooks:
      for _ in range(substeps):
        task.before_substep(physics, action, random_state)
        step()
        task.after_substep(physics, random_state)
    else:
      for _ in range(substeps):
        step()
    task.after_step(physics, random_state)
    steps += 1
    if every_step and steps % stride == 0:
      every_step(env)
    if steps % _PROGRESS_EVERY == 0:
      bar.update(_PROGRESS_EVERY)
    if task.should_terminate_episode(physics):
      terminated = True
      break
    if data.time >= time_limit:
      break
  return steps, terminated, time.perf_counter() - started
