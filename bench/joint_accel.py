"""The whole episode's peak joint acceleration, measured from the simulation: a Markdown table.

    MUJOCO_GL=egl .venv/bin/python bench/joint_accel.py [--tasks plane_name ...]
        [--controllers builtin external] [--pens vertical normal brush]
        [--timings blended minjerk] [--contact] [--json out/bench_joint_accel.json]

For every task, controller mode, pen and timing asked for (by default the four
tasks with their default content, both controllers, the three pens and both
timings), one episode to its end, and from its record the joint accelerations
differenced step by step (2 ms) from the recorded joint velocities, the arm at
rest before the first step: the largest over the whole episode, where it is
(time, joint, and the plan's move: the approach, a pen-up hop, a stroke or the
return) and the largest with the pen down. The external mode is driven by
`policies.builtin`. With `--contact` the sprung nib writes too (pens vertical
and normal).
"""

import argparse
import itertools
import sys

import numpy as np

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.robots import ur5e

_TASKS = ("plane_name", "plane_text", "sphere_name", "sphere_text")


def joint_accelerations(record):
  """(T, 6) joint accelerations, rad/s^2, differenced from the recorded joint velocities.

  The arm starts at rest: the first step's is its velocity over the step.
  """
  velocity = np.concatenate([np.zeros((1, len(ur5e.JOINT_NAMES))), record["joint_vel"]])
  time = np.concatenate([[0.0], record["time"]])
  return np.diff(velocity, axis=0) / np.diff(time)[:, None]


def _move_kind(plan, index):
  move = plan.moves[index]
  if isinstance(move, plan_lib.JointMove):
    return "approach" if index == 0 else "return"
  return "stroke" if move.pen_down else "hop"


def measure(task_name, controller, pen, timing, contact=False):
  """One episode's figures (a dict)."""
  kwargs = dict(controller=controller, pen=pen, timing=timing)
  if contact:
    kwargs["contact"] = True
  env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  policy = policies.builtin(env) if controller == "external" else None
  run = runner.run_episode(env, policy=policy)
  record = env.task.tip_record()
  accel = np.abs(joint_accelerations(record))
  step, joint = np.unravel_index(int(np.argmax(accel)), accel.shape)
  down = record["pen_down"] > 0.5
  return dict(task=task_name, controller=controller, pen=pen, timing=timing, contact=contact,
              episode_s=run.simulated_s, fault=run.fault,
              accel_max_radps2=float(accel.max()), at_s=float(record["time"][step]),
              joint=ur5e.JOINT_NAMES[joint],
              move=_move_kind(env.task.plan, int(record["move"][step])),
              pen_down_accel_max_radps2=float(accel[down].max(initial=0.0)),
              joint_speed_max_radps=float(np.abs(record["joint_vel"]).max()))


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--tasks", nargs="+", default=_TASKS)
  parser.add_argument("--controllers", nargs="+", default=("builtin", "external"))
  parser.add_argument("--pens", nargs="+", default=("vertical", "normal", "brush"))
  parser.add_argument("--timings", nargs="+", default=("blended", "minjerk"))
  parser.add_argument("--contact", action="store_true", help="also the sprung nib (contact=True)")
  parser.add_argument("--json", help="also write the figures to this JSON file")
  args = parser.parse_args()
  cases = [(*case, False) for case in itertools.product(args.tasks, args.controllers, args.pens,
                                                         args.timings)]
  if args.contact:
    cases += [(*case, True) for case in itertools.product(
        args.tasks, args.controllers, [p for p in args.pens if p != "brush"], args.timings)]
  rows = []
  print("| task | controller | pen | timing | contact | episode s | accel max rad/s^2 | at s | "
        "joint | move | pen-down accel max rad/s^2 | joint speed max rad/s |")
  print("|---" * 12 + "|")
  for case in cases:
    r = measure(*case)
    rows.append(r)
    fault = f" (fault: {r['fault']})" if r["fault"] else ""
    print(f"| {r['task']} | {r['controller']} | {r['pen']} | {r['timing']} | "
          f"{'yes' if r['contact'] else 'no'} | {r['episode_s']:.1f}{fault} | "
          f"{r['accel_max_radps2']:.1f} | {r['at_s']:.3f} | {r['joint']} | {r['move']} | "
          f"{r['pen_down_accel_max_radps2']:.1f} | {r['joint_speed_max_radps']:.2f} |",
          flush=True)
  worst = max(rows, key=lambda r: r["accel_max_radps2"])
  print(f"\nworst: {worst['accel_max_radps2']:.1f} rad/s^2 ({worst['task']}, "
        f"{worst['controller']}, {worst['pen']}, {worst['timing']}, at {worst['at_s']:.3f} s, "
        f"{worst['joint']}, {worst['move']})", file=sys.stderr)
  if args.json:
    from robowriter_dmc.rendering import files
    files.save_json(rows, args.json)


if __name__ == "__main__":
  main()
