"""The motion benchmark: writing time, accuracy and speed, against TOPP-RA's bound and mink.

    make bench                       # installs bench/environment.txt, then runs this
    .venv/bin/python bench/motion.py [--json out/bench_motion.json]
                                     [--plot docs/images/stroke_speed.png]

For the four tasks with their default content, under the look-ahead timing
("blended", the default) and the brief's minimum jerk: the simulated episode
time and its pen-down part, wall time and real-time factor of the whole loop
(planner + IK + physics + ink, no rendering, `runner.run_episode`), the tip's
distance to the planned line and to the surface while writing, the fastest
joint, and the largest joint acceleration (the recorded joint velocities
differenced step by step, all episode and with the pen down), all measured
from the simulation. For the blended plans, the time-optimal (TOPP-RA) time
of the same paths under the limits the plan keeps, a lower bound, and our
ratio to it: for the whole episode (the approach and the return in joint
space, the strokes, the pen-up hops under the joints' 0.9 pi rad/s and
25 rad/s^2: `toppra_bound.episode_time_lower_bound`) and for the strokes alone.
Then our IK step against mink's on the same targets (bench/ik_vs_mink.py).
"""

import argparse
import os
import platform
import sys

# One core, one BLAS thread: the real-time factor is a single core's.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if hasattr(os, "sched_setaffinity"):
  os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

# Imported only now: BLAS reads its thread count, once, as numpy loads.
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir))
from bench import ik_vs_mink
from bench import joint_accel
from bench import toppra_bound
import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.grading import report
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.rendering import files

_TASKS = ("plane_name", "plane_text", "sphere_name", "sphere_text")
_TIMINGS = ("blended", "minjerk")
_STROKE = 14  # the stroke whose speed profile is plotted: the last of 昂


def _pen_down_s(plan):
  return sum(m.duration_s for m in plan.moves if isinstance(m, plan_lib.PathMove) and m.pen_down)


def _measure(task_name, timing):
  env = robowriter_dmc.load(task_name, task_kwargs={"timing": timing})
  run = runner.run_episode(env)
  figures = report.evaluate(env.task, wall_time_s=run.wall_s)
  accel = np.abs(joint_accel.joint_accelerations(env.task.tip_record())).max()
  return env, dict(task=task_name, timing=timing, episode_s=run.simulated_s,
                   joint_accel_max_radps2=float(accel),
                   pen_down_s=_pen_down_s(env.task.plan), wall_s=run.wall_s,
                   real_time_factor=run.real_time_factor,
                   line_rms_mm=figures.pen_down_line_error_rms_mm,
                   line_max_mm=figures.pen_down_line_error_max_mm,
                   surface_rms_mm=figures.pen_down_surface_error_rms_mm,
                   surface_max_mm=figures.pen_down_surface_error_max_mm,
                   joint_speed_max_radps=figures.joint_speed_max_radps,
                   writing_joint_accel_max_radps2=figures.pen_down_joint_accel_max_radps2)


def _bound(task_name):
  """TOPP-RA's times for the blended plan's paths, under its limits: a dict of seconds."""
  return toppra_bound.episode_time_lower_bound(task_name)


def _stroke_speeds(env, stroke):
  """(t, measured tip speed) over the `stroke`-th pen-down run of the record."""
  record = env.task.tip_record()
  down = record["pen_down"] > 0.5
  edges = np.flatnonzero(np.diff(np.concatenate([[0], down.astype(int), [0]])))
  start, stop = edges[2 * stroke], edges[2 * stroke + 1]
  tip, time = record["tip"][start - 1:stop + 1], record["time"][start - 1:stop + 1]
  speed = np.linalg.norm(np.diff(tip, axis=0), axis=1) / np.diff(time)
  return time[1:] - time[1], speed


def _plot(envs, path):
  from matplotlib import pyplot as plt
  figure, axes = plt.subplots(figsize=(8, 3.2), dpi=120)
  for timing, style in (("minjerk", "C1"), ("blended", "C0")):
    t, speed = _stroke_speeds(envs[timing], _STROKE)
    axes.plot(t, 1e3 * speed, style, lw=1.5, label=f"{timing}: {t[-1]:.2f} s")
  axes.set_xlabel("time since the pen came down (s)")
  axes.set_ylabel("tip speed (mm/s)")
  axes.set_title(f"plane_name, stroke {_STROKE} (the last of U+6602): measured tip speed")
  axes.legend()
  axes.grid(alpha=0.3)
  figure.tight_layout()
  with files.atomic_path(path) as temporary:
    figure.savefig(temporary, format="png")
  plt.close(figure)


def _table(rows):
  lines = ["| task | timing | episode s | TOPP-RA bound s | ratio | pen-down s | "
           "TOPP-RA pen-down bound s | ratio | wall s | x real time | line RMS mm | line max mm | "
           "surface RMS mm | surface max mm | joint max rad/s | joint accel max rad/s^2 | "
           "joint accel max rad/s^2 (pen down) |",
           "|---" * 17 + "|"]
  for r in rows:
    bounds = ["", "", "", ""]
    if "bound" in r:
      total, down = r["bound"]["total"], r["bound"]["pen_down"]
      bounds = [f"{total:.1f}", f"{r['episode_s'] / total:.2f}", f"{down:.1f}",
                f"{r['pen_down_s'] / down:.2f}"]
    lines.append(f"| {r['task']} | {r['timing']} | {r['episode_s']:.1f} | {bounds[0]} | "
                 f"{bounds[1]} | {r['pen_down_s']:.1f} | {bounds[2]} | {bounds[3]} | "
                 f"{r['wall_s']:.2f} | {r['real_time_factor']:.0f} | "
                 f"{r['line_rms_mm']:.3f} | {r['line_max_mm']:.3f} | {r['surface_rms_mm']:.3f} | "
                 f"{r['surface_max_mm']:.3f} | {r['joint_speed_max_radps']:.2f} | "
                 f"{r['joint_accel_max_radps2']:.1f} | {r['writing_joint_accel_max_radps2']:.1f} |")
  return "\n".join(lines)


def _warm_up():
  """One short episode first: imports, caches and allocator settle before timing."""
  runner.run_episode(robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"}))


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--json", default="out/bench_motion.json")
  parser.add_argument("--plot", default="docs/images/stroke_speed.png")
  args = parser.parse_args()
  _warm_up()
  rows, plot_envs = [], {}
  for task_name in _TASKS:
    for timing in _TIMINGS:
      env, row = _measure(task_name, timing)
      if timing == "blended":
        row["bound"] = _bound(task_name)
      rows.append(row)
      if task_name == "plane_name":
        plot_envs[timing] = env
      print(f"{task_name} {timing}: {row['episode_s']:.1f} s simulated", file=sys.stderr)
  _plot(plot_envs, args.plot)
  print(f"machine: {platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}, numpy {np.__version__}\n")
  print(_table(rows))
  minjerk = {r["task"]: r for r in rows if r["timing"] == "minjerk"}
  for r in rows:
    if r["timing"] == "blended":
      b = r["bound"]
      print(f"\n{r['task']}: blended / minjerk episode time "
            f"{r['episode_s'] / minjerk[r['task']]['episode_s']:.2f}; TOPP-RA bound: approach "
            f"{b['approach']:.2f} s, strokes {b['pen_down']:.2f} s, hops {b['hops']:.2f} s, "
            f"return {b['return']:.2f} s", end="")
  # The other benchmark's own runner: bench/'s scripts are no API.
  ik_rows, _ = ik_vs_mink._benchmark("plane_name", {}, 20.0, False)  # noqa: SLF001
  print("\n\nIK step on plane_name's targets (kinematic loop, 10,000 steps):\n")
  print("| solver | median step us | tip RMS mm | step ours/this | RMS ours/this |")
  print("|---|---|---|---|---|")
  for r in ik_rows:
    print(f"| {r['solver']} | {r['step_median_us']:.1f} | {r['tip_error_rms_mm']:.4f} | "
          f"{r['step_ratio_ours_over']:.2f} | {r['rms_ratio_ours_over']:.2f} |")
  files.save_json(dict(motion=rows, ik=ik_rows), args.json)


if __name__ == "__main__":
  main()
