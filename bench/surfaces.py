"""Issue 20's figures on the surfaces there are today, from the simulated tip: two Markdown tables.

    MUJOCO_GL=egl .venv/bin/python bench/surfaces.py [--json out/bench_surfaces.json]
        [--pictures out/surfaces] [--only vase]

"Hello World, UR5e!" is written on eight surfaces: the bottle lying down
(`plane_text`, surface="cylinder", 4 cm), the bottle pointing at the arm
(axis="y", 6 cm radius, 30 cm label: the text round it), the mug standing
(axis="z", written level from the arm, in three lines), a 4 cm trough (the
inside of the cylinder, convex=False), two meshes
(surface="mesh", from STL files as a student would bring them): a car's door
panel written from above and a vase written level (project_along=(0, 1, 0),
in three lines), the sphere's bowl (`sphere_text`) and its ball
(convex=True); each with the vertical pen, the
pen along the normal (pen="normal") and the sprung nib (contact=True), the
built-in controller, no rendering, on one core.

The line error is where the tool met the surface against the planned strokes
while the pen is down, and the surface error the tip's distance from the
surface then (`report.evaluate`), against text's bounds: 0.3 mm RMS, 1 mm
worst. The character error rate is Tesseract's (`ocr.read_ink`, English)
reading of the ink unrolled onto the writing area's plane: each inked point's
(u, v) along the surface's projection (`projection.to_layout`; straight down,
its (x, y), where a surface has no `projection`), as edit distance over the
text's length; in brackets, the same reading of the planned strokes (what
Tesseract makes of the letters themselves at that size). The pen axis
against the normal is the largest angle between the recorded pen axis and
the surface's inward normal where it inked (for the vertical pen, how steep
the surface is under the ink). A case the task refuses to load is reported
with its `ValueError`, not run. The real-time factor is over `plane_text`'s
with the same text in the same mode (kinematic or contact), measured in the
same run, over CPU time (this thread's: other jobs on the machine do not
count): each the best of `--rounds` episodes, the reference's run right
before each of the case's (the first episode gives the figures).
The second table splits the line error by the slope under the tool.
"""

import argparse
import math
import os
import platform
import tempfile
import time

# One core, one BLAS thread: the real-time factor is a single core's.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if hasattr(os, "sched_setaffinity"):
  os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

# Imported only now: BLAS reads its thread count, once, as numpy loads.
import numpy as np

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import ocr
from robowriter_dmc.grading import report
from robowriter_dmc.planning.surfaces import shapes
from robowriter_dmc.tasks import plan_cache

TEXT = "Hello World, UR5e!"
_CASES = (
    ("bottle lying down, 4 cm", "plane_text", {"surface": "cylinder"}),
    ("bottle, axis y, 6 cm, 30 cm label", "plane_text",
     {"surface": "cylinder", "axis": "y", "radius": 0.06, "length": 0.3}),
    ("mug standing, 4 cm, 10 cm label (wrap)", "plane_text",
     {"surface": "cylinder", "axis": "z", "wrap": True}),
    ("trough (inside), 4 cm", "plane_text", {"surface": "cylinder", "convex": False}),
    ("car door panel (mesh), from above", "plane_text",
     {"surface": "mesh", "mesh": "car_panel.stl"}),
    ("vase (mesh), level (wrap)", "plane_text",
     {"surface": "mesh", "mesh": "vase.stl", "project_along": (0.0, 1.0, 0.0), "wrap": True}),
    ("sphere, bowl", "sphere_text", {}),
    ("sphere, ball (convex)", "sphere_text", {"convex": True}),
)
# Each mode's options, and the mode of plane_text whose real-time factor it is measured over.
_MODES = (("vertical pen", {}, "kinematic"), ("pen=normal", {"pen": "normal"}, "kinematic"),
          ("contact=True", {"contact": True}, "contact"))
_SLOPE_BINS_DEG = (0, 20, 35, 45, 60)
_REFERENCES = (("kinematic", {}), ("contact", {"contact": True}))
_COLUMNS = (
    ("case", "case", "{}"), ("mode", "mode", "{}"), ("cap_height_mm", "cap height mm", "{:.1f}"),
    ("pen_down_line_error_rms_mm", "line RMS mm", "{:.3f}"),
    ("pen_down_line_error_max_mm", "line max mm", "{:.3f}"),
    ("pen_down_surface_error_max_mm", "off surface max mm", "{:.3f}"),
    ("ink_coverage", "coverage", "{:.3f}"), ("cer_both", "OCR CER ink (plan)", "{}"),
    ("over_plane", "x real time / plane_text's", "{:.2f}"),
    ("pen_axis_max_deg", "pen axis vs normal max deg", "{:.1f}"), ("checks", "checks", "{}"))


def unrolled(task, polylines):
  """Polylines on the surface laid back on the writing area's plane: (N, 2) (u, v) arrays, m.

  Args:
    task: the `WritingTask` whose surface they lie on.
    polylines: (N, 3) world points, as `task.ink_polylines()`.

  Returns:
    Each carried back along the surface's projection (`projection.to_layout`),
    or seen from straight above, its (x, y), where the surface has none (the
    plane, the sphere).
  """
  projection = getattr(task.actual_surface, "projection", None)
  if projection is None:
    return [p[:, :2] for p in polylines]
  return [projection.to_layout(p)[:, :2] for p in polylines]


def _cer(polylines, height_m):
  """Tesseract's reading of polylines (English) and its character error rate against TEXT.

  Spaces and line breaks count alike: a wrapped text's lines are its words.
  """
  read = ocr.read_ink(polylines, height_m, languages="eng") if polylines else ""
  return read, ocr.edit_distance(" ".join(read.split()), TEXT) / len(TEXT)


def pen_axis_max_deg(task):
  """The largest angle between the recorded pen axis and the inward normal where it inked, deg."""
  record = task.tip_record()
  inked = record["ink_width"] > 0
  points = task.tool_points(record["tip"][inked], record["surface_distance"][inked])
  inward = -task.actual_surface.normal(points)
  cosine = np.sum(record["pen_axis"][inked] * inward, axis=1)
  return float(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0))).max(initial=0.0))


def line_error_by_slope(task):
  """The pen-down line error binned by the surface's slope under the tool.

  Args:
    task: a `WritingTask` after an episode.

  Returns:
    One (RMS mm, max mm, samples) per `_SLOPE_BINS_DEG` bin, or None where
    none fell: the slope is the angle between the surface normal and the
    pen's approach (up, or against the projection's direction).
  """
  record = task.tip_record()
  down = record["pen_down"] > 0.5
  points = task.tool_points(record["tip"][down], record["surface_distance"][down])
  error_mm = 1e3 * report.distance_to_polylines(points, task.expected_polylines())
  projection = getattr(task.actual_surface, "projection", None)
  approach = np.array([0.0, 0.0, 1.0]) if projection is None else -projection.d
  slope = np.degrees(np.arccos(np.clip(task.actual_surface.normal(points) @ approach, -1, 1)))
  bins = []
  for low, high in zip(_SLOPE_BINS_DEG[:-1], _SLOPE_BINS_DEG[1:]):
    inside = error_mm[(slope >= low) & (slope < high)]
    bins.append((float(np.sqrt(np.mean(inside**2))), float(inside.max()), len(inside))
                if len(inside) else None)
  return bins


def _row(task_name, kwargs, pictures=None):
  """One episode's figures, and its env (rerun for the timing); or the load's refusal, None."""
  plan_cache.clear()  # each case planned afresh, as a first load
  try:
    env = robowriter_dmc.load(task_name, task_kwargs=dict(kwargs, text=TEXT))
  except ValueError as refusal:  # refused before anything runs: reported, not run
    return dict(refused=str(refusal), checks="refused"), None
  run = runner.run_episode(env)
  task = env.task
  figures = report.evaluate(task, wall_time_s=run.wall_s)
  grade = checks.check_episode(task, task_name, run.terminated, figures=figures)
  ink = unrolled(task, task.ink_polylines())
  read, cer = _cer(ink, task.layout.height_m)
  plan_read, plan_cer = _cer(unrolled(task, task.plan_polylines()), task.layout.height_m)
  if pictures:
    from robowriter_dmc.rendering import files  # only to save the pictures (--pictures)
    name = task_name + "".join(f"_{k}-{os.path.basename(v) if k == 'mesh' else v}"
                               for k, v in kwargs.items() if k != "text")
    files.save_image(ocr.ink_image(ink, task.layout.height_m),
                     os.path.join(pictures, f"{name}.png"))
  row = dict(figures.to_json(), cap_height_mm=1e3 * task.layout.height_m, read=read,
             cer=cer, plan_read=plan_read, plan_cer=plan_cer,
             cer_both=f"{cer:.3f} ({plan_cer:.3f})", pen_axis_max_deg=pen_axis_max_deg(task),
             line_error_by_slope=line_error_by_slope(task),
             fault=run.fault, checks=f"{sum(c.passed for c in grade)}/{len(grade)}",
             failed=[c.name for c in grade if not c.passed])
  return row, env


def _cpu_s(env):
  """One episode's CPU time, s: this thread's alone, so the other jobs on a shared machine,
  which its wall time counts, do not enter the ratios."""
  start = time.thread_time()
  runner.run_episode(env)
  return time.thread_time() - start


def _time(rows_envs, references, rounds):
  """Each row's real-time factor, and over plane_text's in its mode, each the best of `rounds`.

  The real-time factor is over CPU time (`_cpu_s`); the reference's episode runs right before
  each of the row's.
  """
  for row, env in rows_envs:
    if env is None:
      continue
    reference_row, reference_env = references[row["timed_as"]]
    best_row = best_reference = math.inf
    for _ in range(rounds):
      best_reference = min(best_reference, _cpu_s(reference_env))
      best_row = min(best_row, _cpu_s(env))
    row["real_time_factor"] = row["simulated_time_s"] / best_row
    row["over_plane"] = row["real_time_factor"] / (
        reference_row["simulated_time_s"] / best_reference)
  for row, env in references.values():
    row["real_time_factor"] = row["simulated_time_s"] / min(
        _cpu_s(env) for _ in range(rounds))


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--json", help="also write the figures to this JSON file")
  parser.add_argument("--pictures", help="also save the unrolled ink OCR reads in this folder")
  parser.add_argument("--rounds", type=int, default=2,
                      help="episodes per case for the real-time factor (the best is kept)")
  parser.add_argument("--only", default="",
                      help="run only the cases whose name contains this, e.g. mesh")
  args = parser.parse_args()
  if not ocr.available():
    raise SystemExit("needs Tesseract (make setup): the OCR column reads the ink")
  runner.run_episode(robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"}))  # warm up
  references = {mode: _row("plane_text", kwargs) for mode, kwargs in _REFERENCES}
  rows_envs = []
  meshes = tempfile.TemporaryDirectory(prefix="robowriter-meshes-")
  for name, mesh in (("car_panel.stl", shapes.car_panel()), ("vase.stl", shapes.vase())):
    mesh.export(os.path.join(meshes.name, name))  # a file, as a student would bring it
  for case, task_name, kwargs in _CASES:
    if args.only not in case:
      continue
    if "mesh" in kwargs:
      kwargs = dict(kwargs, mesh=os.path.join(meshes.name, kwargs["mesh"]))
    for mode, mode_kwargs, timed_as in _MODES:
      row, env = _row(task_name, dict(kwargs, **mode_kwargs), args.pictures)
      rows_envs.append((dict(row, case=case, mode=mode, task=task_name, timed_as=timed_as), env))
  _time(rows_envs, references, args.rounds)
  rows = [row for row, _ in rows_envs]
  print(f"machine: {platform.processor() or platform.machine()}, "
        f"python {platform.python_version()}\n")
  print(f'"{TEXT}"; plane_text\'s real-time factor in this run: '
        + ", ".join(f"{mode} {row['real_time_factor']:.1f}x"
                    for mode, (row, _) in references.items())
        + f" (best of {args.rounds})\n")
  print("| " + " | ".join(title for _, title, _ in _COLUMNS) + " |")
  print("|---" * len(_COLUMNS) + "|")
  for row in rows:
    print("| " + " | ".join(form.format(row[key]) if key in row else "-"
                            for key, _, form in _COLUMNS) + " |")
  print("\nThe line error by the slope under the tool, mm RMS / max (pen-down samples):\n")
  bins = [f"{low}-{high} deg" for low, high in zip(_SLOPE_BINS_DEG[:-1], _SLOPE_BINS_DEG[1:])]
  print("| case | mode | " + " | ".join(bins) + " |\n" + "|---" * (len(bins) + 2) + "|")
  for row in (row for row in rows if "refused" not in row):
    print(f"| {row['case']} | {row['mode']} | " + " | ".join(
        "-" if b is None else f"{b[0]:.3f} / {b[1]:.3f} ({b[2]})"
        for b in row["line_error_by_slope"]) + " |")
  refused = [f"{row['case']}, {row['mode']}: {row['refused']}" for row in rows
             if "refused" in row]
  misread = [f"{row['case']}, {row['mode']}: the ink read {row['read']!r}, the plan "
             f"{row['plan_read']!r}" for row in rows
             if row.get("cer", 0.0) or row.get("plan_cer", 0.0)]
  failed = [f"{row['case']}, {row['mode']}: {', '.join(row['failed'])}"
            + (f" (fault: {row['fault']})" if row["fault"] else "") for row in rows
            if row.get("failed")]
  for title, lines in (("Refused", refused), ("Misread", misread), ("Failed checks", failed)):
    if lines:
      print(f"\n{title}:\n" + "\n".join(lines))
  if args.json:
    from robowriter_dmc.rendering import files  # only to save the table (--json)
    files.save_json(dict(text=TEXT, rounds=args.rounds, rows=rows,
                         references={mode: row for mode, (row, _) in references.items()}),
                    args.json)


if __name__ == "__main__":
  main()
