"""A recorded hand's figures, measured from the simulated pen tip: five Markdown tables.

    MUJOCO_GL=egl .venv/bin/python bench/handwriting.py [--json out/bench_handwriting.json]
        [--markdown out/bench_handwriting.md]

Accuracy: both samples (`li_ang`, `bdalab_loops`) at their default size on
the plane and the sphere, under the look-ahead timing ("blended"), the
writer's own pace ("recorded") and that pace pressed by the recorded force
(pen="brush"); then the recorded pace at height=0.1 m on the plane. The line
error is where the tool met the surface against the planned strokes while
the pen is down, as `report.evaluate` measures it; the ink width range is
`task.ink_widths()`'s (a brush's descents and lifts included).

Replay: what sets K (`recorded_timing`) for each recorded case above. Each
stroke's law at the recorded pace (K = 1) is split into the two limits
`recorded_timing.needed_scale` takes the larger of: the speed
(max v / cap) and the acceleration (sqrt(max |a| / a_max)); the hand's K
is the largest over its strokes, and the binding stroke the one that sets
it. "Plan" is the whole episode (approach and return included).

Rhythm: li_ang on the plane. Along each stroke the recorded speed (its
vertices' arc length over their recorded times) against the simulated
tip's speed, both resampled on the fraction of the stroke's arc length;
the tip's is multiplied by K for "recorded", and by the least-squares scale
for "blended" (its best uniform stretch). The recorded speed is taken as
recorded, and through the replay's own two moving averages (20 ms each at
the recorded pace), which the replay is designed to keep. "Pooled"
correlates every stroke's samples at once, so it also sees which strokes
were fast and which slow.

Brush: li_ang recorded, pen="brush", on the plane: over the pen-down
steps, the recorded force at the tip's fraction along its stroke against
the ink width the simulated brush left there, and that width against the
width the force asks for (`brush.width_from_depth(BrushProfile().pressed(F))`).

Speed: the runner's wall time over MuJoCo's own `mj_step` of the same
model for as many steps (bare, in C, just after each episode), and the
real-time factor against the runner's on plane_text (the default text);
each side the best of three.
"""

import argparse
import copy
import dataclasses
import math
import os
import platform
import time

# One core, one BLAS thread: the real-time factor is a single core's.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if hasattr(os, "sched_setaffinity"):
  os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

# Imported only now: BLAS reads its thread count, once, as numpy loads.
import mujoco
import numpy as np

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import report
from robowriter_dmc.planning import brush
from robowriter_dmc.planning import episode
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import handwriting
from robowriter_dmc.planning import ik
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.planning import recorded_timing
from robowriter_dmc.robots import ur5e

_SAMPLES = ("li_ang", "bdalab_loops")
_TASKS = ("plane_handwriting", "sphere_handwriting")
_SETTINGS = ({"timing": "blended"}, {"timing": "recorded"}, {"timing": "recorded", "pen": "brush"})
# Every sample, task and setting at the default size; then the recorded pace drawn smaller.
_ACCURACY = (*[(task_name, sample, kwargs) for sample in _SAMPLES for task_name in _TASKS
               for kwargs in _SETTINGS],
             *[("plane_handwriting", sample, {"timing": "recorded", "height": 0.1})
               for sample in _SAMPLES])
_SPEED_ROUNDS = 3
_GRID = np.linspace(0.0, 1.0, 201)  # fractions of a stroke's arc length


@dataclasses.dataclass(frozen=True)
class Replay:
  """What sets a hand's K.

  Attributes:
    time_scale: K, as planned (`task.replay_time_scale`).
    by_speed: the largest speed-only K over the strokes.
    by_accel: the largest acceleration-only K over the strokes.
    binding_stroke: the index of the stroke that sets K.
    binding_length_mm, binding_recorded_s: its length and recorded duration.
    peak_speed_mps: the hand's top speed at the recorded pace (K = 1).
  """
  time_scale: float
  by_speed: float
  by_accel: float
  binding_stroke: int
  binding_length_mm: float
  binding_recorded_s: float
  peak_speed_mps: float


@dataclasses.dataclass(frozen=True)
class Rhythm:
  """A recorded speed along the strokes against the simulated tip's (see the docstring).

  Attributes:
    scale: what the tip's speed is multiplied by (K, or `fitted_scale`).
    fitted_scale: the least-squares scale of the tip's speed onto the recorded one.
    pooled_correlation: Pearson's r over every stroke's resampled speeds.
    stroke_correlation_min, stroke_correlation_median: r stroke by stroke.
    weakest_stroke: the stroke of the smallest r.
    relative_rms: RMS(scale * tip - recorded) / RMS(recorded), pooled.
  """
  scale: float
  fitted_scale: float
  pooled_correlation: float
  stroke_correlation_min: float
  stroke_correlation_median: float
  weakest_stroke: int
  relative_rms: float


@dataclasses.dataclass(frozen=True)
class BrushWidth:
  """The recorded force against the simulated brush's ink width, over the pen-down steps.

  Attributes:
    correlation: Pearson's r of force and width, pooled.
    stroke_correlation_median: its median over the strokes.
    light_width_mm, heavy_width_mm: the mean width where F < 0.2 and F > 0.8.
    width_error_rms_mm: the width against the one the force asks for.
  """
  correlation: float
  stroke_correlation_median: float
  light_width_mm: float
  heavy_width_mm: float
  width_error_rms_mm: float


def _load(task_name, sample, **kwargs):
  kwargs = dict(kwargs, inkml=str(handwriting.sample_path(sample)))
  return robowriter_dmc.load(task_name, task_kwargs=kwargs)


def _label(task_name, sample, kwargs):
  return f"{task_name}, {sample}" + "".join(f", {k}={v}" for k, v in kwargs.items())


def _joint_speed_caps(task, axis_mode):
  """The planner's joint-speed cap on the pen (as `episode.plan_episode` makes it), m/s.

  A function of each path, walked along the paths in the order it is given them.
  """
  first = task.surface.project(task.layout.strokes[0].segments[0][0])[0]
  state = {"q": ik.solve(task.kinematics.at, ur5e.REST_POSE, first,
                         episode.pen_axes(axis_mode, task.surface, first),
                         rest_pose=ur5e.REST_POSE)}

  def caps(points):
    limits, state["q"] = ik.pen_speed_limits(task.kinematics.at, state["q"], points,
                                             episode.JOINT_SPEED_LIMIT_RADPS,
                                             episode.pen_axes(axis_mode, task.surface, points))
    return limits
  return caps


def _replay(task):
  """The `Replay` of a task planned with timing="recorded"."""
  timing = plan_lib.make_timing("recorded", **task.settings.timing_params)
  axis_mode = "normal" if task.pen_mode == "brush" else task.pen_mode
  caps_of = _joint_speed_caps(task, axis_mode)
  by_speed, by_accel, peak, needs = [], [], 0.0, []
  for move in task.plan.moves:
    law = getattr(move, "law", None)
    if not isinstance(law, recorded_timing.ReplayLaw):
      continue
    at_pace = recorded_timing.replayed(law.vertex_arc_m, law.vertex_time_s, law.smoothing_s)
    arc = geometry.cumulative_length(move.points)
    cap = np.interp(at_pace.s, arc, np.minimum(timing.pen_speed_mps, caps_of(move.points)))
    bend = np.interp(at_pace.s, arc, lookahead.curvature(move.points, timing.curvature_window_m))
    along = np.gradient(at_pace.speed, at_pace.clock_s)
    accel = np.hypot(along, at_pace.speed**2 * bend)
    by_speed.append(float(np.max(at_pace.speed / cap)))
    by_accel.append(math.sqrt(float(np.max(accel)) / timing.pen_accel_mps2))
    peak = max(peak, float(at_pace.speed.max()))
    needs.append((law.needed_scale, arc[-1], law.vertex_time_s[-1]))
    split = max(1.0, by_speed[-1], by_accel[-1])
    if abs(split - law.needed_scale) > 1e-6 * law.needed_scale:  # the split must add up
      raise AssertionError(f"speed/accel split {split} != the planner's {law.needed_scale}")
  binding = int(np.argmax([n for n, _, _ in needs]))
  return Replay(time_scale=task.replay_time_scale, by_speed=max(by_speed),
                by_accel=max(by_accel), binding_stroke=binding,
                binding_length_mm=1e3 * needs[binding][1],
                binding_recorded_s=float(needs[binding][2]), peak_speed_mps=peak)


def _stroke_runs(task, record):
  """(start, stop) of each stroke's pen-down steps; one run per stroke, in order."""
  found = geometry.runs(record["pen_down"] > 0.5)
  if len(found) != len(task.layout.strokes):
    raise AssertionError(f"{len(found)} pen-down runs for {len(task.layout.strokes)} strokes")
  return found


def _fraction(points):
  """(N,) each point's fraction of the polyline's arc length."""
  arc = geometry.cumulative_length(points)
  return arc / max(arc[-1], 1e-15)


def _vertices(stroke):
  return np.array([s[0] for s in stroke.segments] + [stroke.segments[-1][-1]], dtype=float)


def _speeds_on_grid(task):
  """[(recorded, smoothed, tip)] speeds of each stroke on `_GRID`, m/s.

  The recorded speed is the stroke's vertices' arc length (in the task's
  metres) over their recorded times; the smoothed one is the same pace
  through the replay's two moving averages at K = 1 (`recorded_timing.replayed`).
  """
  smoothing_s = plan_lib.make_timing("recorded", **task.settings.timing_params).replay_smoothing_s
  record = task.tip_record()
  profiles = []
  for stroke, (start, stop) in zip(task.layout.strokes, _stroke_runs(task, record)):
    arc = geometry.cumulative_length(_vertices(stroke))
    dt = np.diff(stroke.time_s)
    moving = dt > 0
    middle = ((arc[:-1] + arc[1:]) / 2 / arc[-1])[moving]
    recorded = np.diff(arc)[moving] / dt[moving]
    law = recorded_timing.replayed(arc, stroke.time_s, smoothing_s)
    advancing = np.concatenate([[True], np.diff(law.s) > 0])
    tip = task.tool_points(record["tip"][start:stop], record["surface_distance"][start:stop])
    tip_speed = np.linalg.norm(np.diff(tip, axis=0), axis=1) / np.diff(record["time"][start:stop])
    fraction = _fraction(tip)
    profiles.append((np.interp(_GRID, middle, recorded),
                     np.interp(_GRID, law.s[advancing] / arc[-1], law.speed[advancing]),
                     np.interp(_GRID, (fraction[:-1] + fraction[1:]) / 2, tip_speed)))
  return profiles


def _rhythm(profiles, reference, scale=None):
  """The `Rhythm` of `_speeds_on_grid`'s profiles against the reference's (0 raw, 1 smoothed).

  The tip's speed is multiplied by `scale`, or by the fitted scale if None.
  """
  recorded = [p[reference] for p in profiles]
  tips = [p[2] for p in profiles]
  pooled, tip = np.concatenate(recorded), np.concatenate(tips)
  fitted = float(pooled @ tip / (tip @ tip))
  scale = fitted if scale is None else scale
  strokes = [float(np.corrcoef(r, t)[0, 1]) for r, t in zip(recorded, tips)]
  return Rhythm(scale=scale, fitted_scale=fitted,
                pooled_correlation=float(np.corrcoef(pooled, tip)[0, 1]),
                stroke_correlation_min=min(strokes),
                stroke_correlation_median=float(np.median(strokes)),
                weakest_stroke=int(np.argmin(strokes)),
                relative_rms=float(np.sqrt(np.mean((scale * tip - pooled)**2))
                                   / np.sqrt(np.mean(pooled**2))))


def _brush_width(task):
  """The `BrushWidth` of an episode written with pen="brush"."""
  record = task.tip_record()
  forces, widths, strokes = [], [], []
  for stroke, (start, stop) in zip(task.layout.strokes, _stroke_runs(task, record)):
    tip = task.tool_points(record["tip"][start:stop], record["surface_distance"][start:stop])
    force = np.interp(_fraction(tip), _fraction(_vertices(stroke)), stroke.force)
    width = record["ink_width"][start:stop]
    forces.append(force)
    widths.append(width)
    strokes.append(float(np.corrcoef(force, width)[0, 1]))
  force, width = np.concatenate(forces), np.concatenate(widths)
  asked = brush.width_from_depth(brush.BrushProfile().pressed(force))
  return BrushWidth(correlation=float(np.corrcoef(force, width)[0, 1]),
                    stroke_correlation_median=float(np.median(strokes)),
                    light_width_mm=1e3 * float(width[force < 0.2].mean()),
                    heavy_width_mm=1e3 * float(width[force > 0.8].mean()),
                    width_error_rms_mm=1e3 * float(np.sqrt(np.mean((width - asked)**2))))


def _mj_step_wall_s(env, steps):
  """MuJoCo's own `steps` steps of the env's model from its start pose, no Python between, s."""
  env.reset()
  model, data = env.physics.model.ptr, copy.copy(env.physics.data.ptr)
  started = time.perf_counter()
  mujoco.mj_step(model, data, nstep=steps)
  return time.perf_counter() - started


def _speeds(cases):
  """Speed rows: each (label, env) run `_SPEED_ROUNDS` times, each run beside its mj_step.

  Each side keeps its best (shortest) wall time over the rounds: the same
  treatment for both on a shared machine.
  """
  rows = [dict(case=label, wall_s=math.inf, mj_step_s=math.inf) for label, _ in cases]
  for _ in range(_SPEED_ROUNDS):
    for row, (_, env) in zip(rows, cases):
      run = runner.run_episode(env)
      bare_s = _mj_step_wall_s(env, run.steps)
      row.update(simulated_s=run.simulated_s, steps=run.steps,
                 wall_s=min(row["wall_s"], run.wall_s), mj_step_s=min(row["mj_step_s"], bare_s))
  for row in rows:
    row.update(real_time_factor=row["simulated_s"] / row["wall_s"],
               over_mj_step=row["wall_s"] / row["mj_step_s"])
    row["over_text"] = row["real_time_factor"] / rows[0]["real_time_factor"]
  return rows


def _accuracy(cases):
  """The accuracy rows, and the `Replay` of each recorded ballpoint case, by label."""
  rows, replays, envs = [], {}, {}
  for task_name, sample, kwargs in cases:
    label = _label(task_name, sample, kwargs)
    env = _load(task_name, sample, **kwargs)
    run = runner.run_episode(env)
    figures = report.evaluate(env.task, wall_time_s=run.wall_s)
    grade = checks.check_episode(env.task, task_name, run.terminated, figures=figures)
    widths = np.concatenate(env.task.ink_widths()) * 1e3
    k = figures.replay_time_scale
    rows.append(dict(figures.to_json(), case=label, k="-" if k is None else f"{k:.2f}",
                     ink_width_mm=f"{widths.min():.2f}-{widths.max():.2f}",
                     checks=f"{sum(c.passed for c in grade)}/{len(grade)}",
                     failed=[c.name for c in grade if not c.passed]))
    if kwargs.get("timing") == "recorded" and "pen" not in kwargs:
      replays[label] = _replay(env.task)
    if task_name == "plane_handwriting" and sample == "li_ang" and "height" not in kwargs:
      envs[kwargs.get("pen", kwargs["timing"])] = env  # for the rhythm, the brush and the speed
  return rows, replays, envs


def _replay_rows(accuracy, replays):
  """The replay table's rows: each recorded hand's `Replay` and its plan against blended's."""
  plans = {row["case"]: row["plan_duration_s"] for row in accuracy}
  rows = []
  for task_name, sample, kwargs in _ACCURACY:
    if kwargs.get("timing") != "recorded" or "pen" in kwargs:
      continue
    size = {k: v for k, v in kwargs.items() if k == "height"}
    blended = _label(task_name, sample, dict(timing="blended", **size))
    if blended not in plans:
      plans[blended] = _load(task_name, sample, timing="blended", **size).task.plan.duration_s
    replay = replays[_label(task_name, sample, kwargs)]
    recorded_s = plans[_label(task_name, sample, kwargs)]
    rows.append(dict(
        dataclasses.asdict(replay), task=task_name, sample=sample,
        size="default" if not size else f"height {size['height']} m",
        binds="acceleration" if replay.by_accel > replay.by_speed else "speed",
        binding=(f"{replay.binding_stroke} ({replay.binding_length_mm:.0f} mm in "
                 f"{1e3 * replay.binding_recorded_s:.0f} ms)"),
        recorded_plan_s=recorded_s, blended_plan_s=plans[blended],
        ratio=f"{recorded_s:.1f} / {plans[blended]:.1f} = {recorded_s / plans[blended]:.2f}"))
  return rows


def _table(columns, rows):
  lines = ["| " + " | ".join(title for _, title, _ in columns) + " |",
           "|---" * len(columns) + "|"]
  for row in rows:
    lines.append("| " + " | ".join(form.format(row[key]) for key, _, form in columns) + " |")
  return lines


_ACCURACY_COLUMNS = (
    ("case", "case", "{}"), ("k", "K", "{}"),
    ("plan_duration_s", "plan s", "{:.1f}"), ("real_time_factor", "x real time", "{:.1f}"),
    ("pen_down_line_error_rms_mm", "off line RMS mm", "{:.3f}"),
    ("pen_down_line_error_max_mm", "off line max mm", "{:.3f}"),
    ("pen_down_surface_error_max_mm", "off surface max mm", "{:.3f}"),
    ("ink_coverage", "coverage", "{:.3f}"), ("ink_width_mm", "ink width mm", "{}"),
    ("pen_down_joint_speed_max_radps", "pen-down joint max rad/s", "{:.2f}"),
    ("checks", "checks passed", "{}"))
_REPLAY_COLUMNS = (
    ("task", "task", "{}"), ("sample", "sample", "{}"), ("size", "size", "{}"),
    ("peak_speed_mps", "top speed at K=1 m/s", "{:.2f}"), ("by_speed", "K speed only", "{:.2f}"),
    ("by_accel", "K accel only", "{:.2f}"), ("time_scale", "K", "{:.2f}"),
    ("binds", "binds", "{}"), ("binding", "binding stroke", "{}"),
    ("ratio", "plan s recorded / blended", "{}"))
_RHYTHM_COLUMNS = (
    ("timing", "timing", "{}"), ("reference", "recorded speed", "{}"),
    ("scale", "tip speed x", "{:.2f}"), ("fitted_scale", "fitted scale", "{:.2f}"),
    ("pooled_correlation", "r pooled", "{:.3f}"),
    ("stroke_correlation_median", "r per stroke, median", "{:.3f}"),
    ("weakest", "r per stroke, min (stroke)", "{}"),
    ("relative_rms", "RMS difference / RMS recorded", "{:.3f}"))
_BRUSH_COLUMNS = (
    ("correlation", "r force-width pooled", "{:.4f}"),
    ("stroke_correlation_median", "r per stroke, median", "{:.4f}"),
    ("light_width_mm", "width at F < 0.2 mm", "{:.2f}"),
    ("heavy_width_mm", "width at F > 0.8 mm", "{:.2f}"),
    ("width_error_rms_mm", "width vs asked RMS mm", "{:.3f}"))
_SPEED_COLUMNS = (
    ("case", "case", "{}"), ("simulated_s", "simulated s", "{:.1f}"),
    ("real_time_factor", "x real time", "{:.1f}"), ("over_text", "/ plane_text's", "{:.2f}"),
    ("over_mj_step", "runner / bare mj_step", "{:.2f}"))


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--json", help="also write the figures to this JSON file")
  parser.add_argument("--markdown", help="also write the tables to this Markdown file")
  args = parser.parse_args()
  runner.run_episode(robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"}))  # warm up
  accuracy, replays, envs = _accuracy(_ACCURACY)
  replay = _replay_rows(accuracy, replays)
  rhythm = []
  for timing in ("recorded", "blended"):
    task = envs[timing].task
    profiles = _speeds_on_grid(task)
    for reference, name in ((0, "as recorded"), (1, "smoothed 2 x 20 ms")):
      found = _rhythm(profiles, reference, task.replay_time_scale)
      rhythm.append(dict(dataclasses.asdict(found), timing=timing, reference=name,
                         weakest=f"{found.stroke_correlation_min:.3f} "
                                 f"({found.weakest_stroke})"))
  brushed = dataclasses.asdict(_brush_width(envs["brush"].task))
  speed = _speeds([("plane_text (default text)", robowriter_dmc.load("plane_text")),
                   *[(_label("plane_handwriting", "li_ang", kwargs), envs[name])
                     for name, kwargs in zip(("blended", "recorded", "brush"), _SETTINGS)]])
  lines = [f"machine: {platform.processor() or platform.machine()}, python "
           f"{platform.python_version()}", "",
           "Accuracy:", "", *_table(_ACCURACY_COLUMNS, accuracy), "",
           "Replay (timing=recorded): what sets K:", "", *_table(_REPLAY_COLUMNS, replay), "",
           "Rhythm kept (plane_handwriting, li_ang): the recorded speed against the tip's, "
           "along each stroke:", "", *_table(_RHYTHM_COLUMNS, rhythm), "",
           "Brush (plane_handwriting, li_ang, timing=recorded, pen=brush): the recorded force "
           "against the ink width:", "", *_table(_BRUSH_COLUMNS, [brushed]), "",
           f"Speed (one core; the best of {_SPEED_ROUNDS} runs each):", "",
           *_table(_SPEED_COLUMNS, speed)]
  failed = [f"{row['case']}: {', '.join(row['failed'])}" for row in accuracy if row["failed"]]
  if failed:
    lines += ["", "Failed checks:", *failed]
  text = "\n".join(lines) + "\n"
  print(text, end="")
  if args.json or args.markdown:
    from robowriter_dmc.rendering import files  # only to save the tables
    if args.json:
      files.save_json(dict(accuracy=accuracy, replay=replay, rhythm=rhythm, brush=brushed,
                           speed=speed), args.json)
    if args.markdown:
      files.save_text(text, args.markdown)


if __name__ == "__main__":
  main()
