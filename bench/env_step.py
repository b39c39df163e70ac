"""`env.step` with every observation built, the fast runner and MuJoCo's own `mj_step`, in one run.

    MUJOCO_GL=egl .venv/bin/python bench/env_step.py [--rounds 3] [--only plane_text ...]

Per task (default content, one core, one BLAS thread), in turns, `--rounds`
times: the fast runner (`runner.run_episode`, no observations), `env.step`
with zero actions (the built-in mode: every observation, the reward and the
discount), and MuJoCo's own `mj_step` of the same compiled model
(`env.physics.model.ptr`, a copy of its `data.ptr` just after a reset) for
as many steps, bare, in C. Then once, the external mode stepped by
`policies.builtin`.

Real-time factors are simulated over wall time. The ratios are of CPU time
(`time.thread_time`): on a machine shared with other work, the wall time
counts what the others ran while this waited, the CPU time does not. Each
side keeps its best round. `env.step / runner` is a speed (the runner's
time over env.step's: 1 would be as fast); `runner / mj_step` and
`env.step / mj_step` are times (how many bare MuJoCo steps one step costs).

Then where one step's time goes, under cProfile (plane_text): of `env.step`
and of the runner's step, by the functions that do it.
"""

import argparse
import copy
import cProfile
import os
import pstats
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if hasattr(os, "sched_setaffinity"):
  os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

# Imported only now: BLAS reads its thread count, once, as numpy loads.
import mujoco
import numpy as np

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies

_TASKS = ("plane_name", "plane_text", "sphere_name", "sphere_text")
_PROFILED_STEPS = 5000
# What a step spends its time in: (label, [(file name's end, function), ...]), summed.
_TASK_PARTS = (
    ("task.before_step (controller, IK)", [("tasks/writing.py", "before_step")]),
    ("  the IK's step", [("planning/ik.py", "tracking_velocity")]),
    ("task.after_step (record, faults, plan)", [("tasks/writing.py", "after_step")]),
    ("  the plan's clock", [("tasks/plan_clock.py", "advance")]),
    ("  the record", [("tasks/ink.py", "append")]),
    ("  the fault watch", [("tasks/faults.py", "check")]),
)
_RUNNER_PARTS = _TASK_PARTS + (
    ("physics step (MuJoCo)", [("dm_control_compat.py", "unchecked_step")]),
)
_ENV_PARTS = _TASK_PARTS + (
    ("physics step (MuJoCo, and its check)", [("dm_control_compat.py", "checked_step"),
                                              ("mujoco/engine.py", "step")]),
    ("observations (scheduled)", [("dm_control_compat.py", "prepare_for_next_control_step"),
                                  ("observation/updater.py", "prepare_for_next_control_step")]),
    ("observations (updated: read)", [("dm_control_compat.py", "update"),
                                      ("dm_control_compat.py", "observe_one_step"),
                                      ("observation/updater.py", "update")]),
    ("observations (handed out)", [("dm_control_compat.py", "get_observation"),
                                   ("observation/updater.py", "get_observation")]),
    ("reward", [("tasks/writing.py", "get_reward")]),
)


def _timed(function, *args):
  """(what `function(*args)` returns, its wall s, its CPU s)."""
  wall, cpu = time.perf_counter(), time.thread_time()
  result = function(*args)
  return result, time.perf_counter() - wall, time.thread_time() - cpu


def _stepped(env, policy=None):
  """Steps an episode of `env` through `env.step` (zeros, or `policy`); the steps taken."""
  timestep = env.reset()
  steps = 0
  zeros = np.zeros(env.action_spec().shape)
  while not timestep.last():
    timestep = env.step(zeros if policy is None else policy(timestep))
    steps += 1
  return steps


def _mj_step(env, steps):
  """MuJoCo's own `steps` steps of the env's model from its start pose, no Python between."""
  env.reset()
  model, data = env.physics.model.ptr, copy.copy(env.physics.data.ptr)
  mujoco.mj_step(model, data, nstep=steps)


def _row(task_name, rounds):
  env = robowriter_dmc.load(task_name)
  wall = dict(runner=np.inf, env_step=np.inf)
  cpu = dict(runner=np.inf, env_step=np.inf, mj_step=np.inf)
  for _ in range(rounds):
    run, runner_wall, runner_cpu = _timed(runner.run_episode, env)
    steps, env_wall, env_cpu = _timed(_stepped, env)
    assert steps == run.steps, "env.step and the runner took different episodes"
    _, _, mj_cpu = _timed(_mj_step, env, run.steps)
    wall = dict(runner=min(wall["runner"], runner_wall), env_step=min(wall["env_step"], env_wall))
    cpu = dict(runner=min(cpu["runner"], runner_cpu), env_step=min(cpu["env_step"], env_cpu),
               mj_step=min(cpu["mj_step"], mj_cpu))
  external = robowriter_dmc.load(task_name, task_kwargs={"controller": "external"})
  _, external_wall, _ = _timed(_stepped, external, policies.builtin(external))
  simulated_s = run.simulated_s
  return (f"| {task_name} | {run.steps} | {simulated_s / wall['runner']:.1f} | "
          f"{simulated_s / wall['env_step']:.1f} | {cpu['runner'] / cpu['env_step']:.2f} | "
          f"{cpu['runner'] / cpu['mj_step']:.1f} | {cpu['env_step'] / cpu['mj_step']:.1f} | "
          f"{simulated_s / external_wall:.1f} |")


def _breakdown(stats, total, parts):
  for label, functions in parts:
    cumulative = sum(v[3] for k, v in stats.items()
                     if any(k[0].endswith(f) and k[2] == name for f, name in functions))
    print(f"  {label:42s} {100 * cumulative / total:5.1f} %")


def _profile():
  env = robowriter_dmc.load("plane_text")
  env.reset()
  zeros = np.zeros(6)
  profile = cProfile.Profile()
  profile.enable()
  for _ in range(_PROFILED_STEPS):
    env.step(zeros)
  profile.disable()
  stats = pstats.Stats(profile).stats
  total = sum(v[3] for k, v in stats.items()
              if k[2] == "step" and k[0].endswith(("composer/environment.py",
                                                   "robowriter_dmc/dm_control_compat.py"))
              and v[0] == _PROFILED_STEPS)  # the environment's own step, once a step
  print(f"\nwhere one env.step goes (plane_text, cProfile, {1e6 * total / _PROFILED_STEPS:.0f} "
        "us/step under the profiler):")
  _breakdown(stats, total, _ENV_PARTS)

  profile = cProfile.Profile()
  profile.enable()
  run = runner.run_episode(env)
  profile.disable()
  stats = pstats.Stats(profile).stats
  total = sum(v[3] for k, v in stats.items() if k[2] == "_fast_loop")
  print(f"\nwhere one runner step goes (plane_text, cProfile, {1e6 * total / run.steps:.0f} "
        "us/step under the profiler):")
  _breakdown(stats, total, _RUNNER_PARTS)


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--rounds", type=int, default=3, help="runs of each, the best kept")
  parser.add_argument("--only", nargs="*", default=_TASKS, choices=_TASKS, help="tasks to run")
  args = parser.parse_args()
  runner.run_episode(robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"}))  # warm up
  print("| task | steps | runner x real time | env.step x real time | env.step / runner | "
        "runner / mj_step | env.step / mj_step | external + policies.builtin x real time |")
  print("|---|---|---|---|---|---|---|---|")
  for task_name in args.only:
    print(_row(task_name, args.rounds), flush=True)
  _profile()


if __name__ == "__main__":
  main()
