"""The drawing tasks' figures, measured from the simulated pen tip: two Markdown tables.

    MUJOCO_GL=egl .venv/bin/python bench/drawings.py [--json out/bench_drawings.json]

Accuracy: the default drawing (the house with a sun, 36 cm tall) on the plane
and the sphere (bowl and ball), the built-in controller and the external mode
under `policies.builtin`; the line error is where the tool met the surface
against the planned strokes while the pen is down, as `report.evaluate`
measures it for text.

Travel: the busy drawing (the night sky: 360 small shapes in a random
order) in the order vpype sorts it against its file's own order. The pen-up
metres and seconds are the plans' (each hop's 5 cm lift, the way across and
the descent; `plan.Plan.pen_up_travel`), the episode seconds the plans'
durations; the sorted order is also run, its episode measured. "Straight" is
the pen-up distance between strokes as the crow flies (vpype's
`pen_up_length`), what linesort minimises. Load is the task's construction
(reading, ordering, planning) in wall-clock seconds.
"""

import argparse
import os
import platform
import time

# One core, one BLAS thread: the real-time factor is a single core's.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if hasattr(os, "sched_setaffinity"):
  os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

# Imported only now: BLAS reads its thread count, once, as numpy loads.
import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import report
from robowriter_dmc.planning import drawing
from robowriter_dmc.planning import svg
from robowriter_dmc.tasks import plan_cache

_ACCURACY = (("plane_drawing", {}), ("plane_drawing", {"controller": "external"}),
             ("sphere_drawing", {}), ("sphere_drawing", {"convex": True}),
             ("sphere_drawing", {"controller": "external"}))
_ACCURACY_COLUMNS = (
    ("strokes", "strokes", "{}"), ("segments", "segments", "{}"),
    ("load_s", "load s", "{:.1f}"), ("simulated_time_s", "simulated s", "{:.1f}"),
    ("real_time_factor", "x real time", "{:.1f}"),
    ("pen_down_line_error_rms_mm", "off line RMS mm", "{:.3f}"),
    ("pen_down_line_error_max_mm", "off line max mm", "{:.3f}"),
    ("pen_down_surface_error_max_mm", "off surface max mm", "{:.3f}"),
    ("ink_coverage", "coverage", "{:.3f}"), ("joint_speed_max_radps", "joint max rad/s", "{:.2f}"),
    ("checks", "checks passed", "{}"))
_TRAVEL = (("plane_drawing", {"svg": svg.NIGHT_SKY_PATH}),
           ("sphere_drawing", {"svg": svg.NIGHT_SKY_PATH}))


def _accuracy_row(task_name, kwargs):
  plan_cache.clear()  # a first load's time, planning included (a second reuses the plan)
  started = time.perf_counter()
  env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  load_s = time.perf_counter() - started
  policy = policies.builtin(env) if kwargs.get("controller") == "external" else None
  run = runner.run_episode(env, policy)
  figures = report.evaluate(env.task, wall_time_s=run.wall_s)
  grade = checks.check_episode(env.task, task_name, run.terminated, figures=figures)
  return dict(figures.to_json(), strokes=len(env.task.layout.strokes),
              segments=env.task.drawing.segments, load_s=load_s,
              checks=f"{sum(c.passed for c in grade)}/{len(grade)}")


def _travel_row(task_name, kwargs):
  plan_cache.clear()
  started = time.perf_counter()
  env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  load_s = time.perf_counter() - started
  started = time.perf_counter()
  env.task.file_order_plan()  # planned once: the report reads it
  file_plan_s = time.perf_counter() - started
  run = runner.run_episode(env)
  figures = report.evaluate(env.task, wall_time_s=run.wall_s)
  drawn = env.task.drawing
  return dict(
      task=task_name, strokes=len(drawn.layout.strokes), load_s=load_s, file_plan_s=file_plan_s,
      straight_m=drawing.pen_up_m(drawing.polylines_of(drawn.layout)),
      file_straight_m=drawing.pen_up_m(drawing.polylines_of(drawn.file_order)),
      pen_up_m=figures.pen_up_travel_m, file_pen_up_m=figures.file_order_pen_up_travel_m,
      pen_up_s=figures.pen_up_travel_s, file_pen_up_s=figures.file_order_pen_up_travel_s,
      plan_s=figures.plan_duration_s, file_plan_duration_s=figures.file_order_plan_duration_s,
      simulated_s=figures.simulated_time_s, wall_s=run.wall_s,
      line_rms_mm=figures.pen_down_line_error_rms_mm,
      line_max_mm=figures.pen_down_line_error_max_mm)


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--json", help="also write the figures to this JSON file")
  args = parser.parse_args()
  runner.run_episode(robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"}))  # warm up
  accuracy = []
  for task_name, kwargs in _ACCURACY:
    label = task_name + "".join(f", {k}={v}" for k, v in kwargs.items())
    accuracy.append(dict(case=label, **_accuracy_row(task_name, kwargs)))
  travel = [_travel_row(task_name, kwargs) for task_name, kwargs in _TRAVEL]
  print(f"machine: {platform.processor() or platform.machine()}, "
        f"python {platform.python_version()}\n")
  print("The default drawing (house.svg):\n")
  print("| case | " + " | ".join(c[1] for c in _ACCURACY_COLUMNS) + " |")
  print("|---" * (len(_ACCURACY_COLUMNS) + 1) + "|")
  for row in accuracy:
    print(f"| {row['case']} | "
          + " | ".join(f.format(row[k]) for k, _, f in _ACCURACY_COLUMNS) + " |")
  print("\nThe busy drawing (night_sky.svg), vpype's order against the file's:\n")
  print("| task | strokes | straight m | pen-up m | pen-up s | episode s (planned) | "
        "episode s (simulated) | load s | line RMS / max mm |")
  print("|---|---|---|---|---|---|---|---|---|")
  for row in travel:
    print(f"| {row['task']} | {row['strokes']} | {row['straight_m']:.1f} vs "
          f"{row['file_straight_m']:.1f} | {row['pen_up_m']:.1f} vs {row['file_pen_up_m']:.1f} | "
          f"{row['pen_up_s']:.0f} vs {row['file_pen_up_s']:.0f} | {row['plan_s']:.0f} vs "
          f"{row['file_plan_duration_s']:.0f} | {row['simulated_s']:.0f} | "
          f"{row['load_s']:.0f} (file's order: {row['file_plan_s']:.0f} more) | "
          f"{row['line_rms_mm']:.3f} / {row['line_max_mm']:.3f} |")
  if args.json:
    from robowriter_dmc.rendering import files  # only to save the tables (--json)
    files.save_json(dict(accuracy=accuracy, travel=travel), args.json)


if __name__ == "__main__":
  main()
