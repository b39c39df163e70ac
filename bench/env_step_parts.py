"""What each part of `env.step` costs over the runner's step, in the loop: each taken away in turn.

    MUJOCO_GL=egl .venv/bin/python bench/env_step_parts.py [--task plane_text] [--chunks 80]

Each variant steps an environment of its own (its own physics) in chunks of
400 steps, the variants' chunks taken in turns, so that the machine's other
work falls on all of them alike; each variant's median CPU time a step
(`time.thread_time`) is printed, with its median excess over the runner's
loop (the runner's own calls: the task's hooks and MuJoCo's step) in the
same turns. The variants: `env.step` as it is; with its observations made for
nothing (one dict handed out again); and with, on top of that, the reward a
constant, the caller's action `actions.ZEROS` (as the runner passes it)
instead of `np.zeros(6)`, and the physics' step unchecked. What a part costs
in the loop is often several times what it costs timed alone (docs/motion.md,
"env.step, the runner and MuJoCo's own step").
"""

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if hasattr(os, "sched_setaffinity"):
  os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

# Imported only now: BLAS reads its thread count, once, as numpy loads.
import numpy as np

import robowriter_dmc
from robowriter_dmc import dm_control_compat
from robowriter_dmc.tasks import actions

_CHUNK = 400


def _runners_loop(env):
  """A function taking n steps as `runner.run_episode`'s loop takes them, resetting at the end."""
  env.reset()
  task, physics, random_state = env.task, env.physics, env.random_state
  step = dm_control_compat.unchecked_physics_step(physics)
  data, time_limit = physics.data.ptr, dm_control_compat.time_limit_s(env)

  def run(n):
    for _ in range(n):
      task.before_step(physics, actions.ZEROS, random_state)
      step()
      task.after_step(physics, random_state)
      if task.should_terminate_episode(physics) or data.time >= time_limit:
        env.reset()
  return run


def _env_steps(env, action):
  """A function taking n steps of `env.step(action)`, stepping on through each reset."""
  timesteps = [env.reset()]

  def run(n):
    timestep = timesteps[0]
    for _ in range(n):
      timestep = env.step(action)
      if timestep.last():
        timestep = env.step(action)  # the reset
    timesteps[0] = timestep
  return run


def _variant(task_name, free_observations=False, constant_reward=False, zeros=False,
             unchecked=False):
  env = robowriter_dmc.load(task_name)
  if free_observations:
    env.reset()
    observations = env.task.observables["joint_pos"].observations  # the task's, all of them
    once = observations.read()
    observations.read = lambda: once  # the updater takes it at the next reset
  if constant_reward:
    env.task.get_reward = lambda physics: 1.0
  if unchecked:
    unchecked_step = dm_control_compat.unchecked_physics_step
    env._physics_step_now = lambda: unchecked_step(env.physics)  # noqa: SLF001  (the step, bare)
  return _env_steps(env, actions.ZEROS if zeros else np.zeros(6))


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--task", default="plane_text")
  parser.add_argument("--chunks", type=int, default=80, help=f"chunks of {_CHUNK} steps each")
  args = parser.parse_args()
  free = dict(free_observations=True)
  variants = {
      "the runner's loop": _runners_loop(robowriter_dmc.load(args.task)),
      "env.step": _variant(args.task),
      "  observations free": _variant(args.task, **free),
      "  and the reward": _variant(args.task, constant_reward=True, **free),
      "  and actions.ZEROS": _variant(args.task, zeros=True, **free),
      "  and no physics check": _variant(args.task, unchecked=True, **free),
      "  all four": _variant(args.task, constant_reward=True, zeros=True, unchecked=True, **free),
  }
  for run in variants.values():
    run(200)  # warm up
  times = {name: [] for name in variants}
  for _ in range(args.chunks):
    for name, run in variants.items():
      started = time.thread_time()
      run(_CHUNK)
      times[name].append((time.thread_time() - started) / _CHUNK * 1e6)
  runner = np.array(times["the runner's loop"])
  print(f"{args.task}, {args.chunks} chunks of {_CHUNK} steps, medians:")
  print("| variant | us a step | over the runner's loop, us | speed against it |")
  print("|---|---|---|---|")
  for name, values in times.items():
    values = np.array(values)
    print(f"| {name.strip()} | {np.median(values):.1f} | {np.median(values - runner):.1f} | "
          f"{np.median(runner / values):.2f} |")


if __name__ == "__main__":
  main()
