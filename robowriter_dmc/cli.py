"""The `robowriter` command line: list the tasks, run one and export its results, fetch font data.

    robowriter tasks
    robowriter tasks sphere_text
    robowriter run sphere_text --text "Hello" --out out/
    robowriter run plane_text --policy my_controller.py:make_policy
    robowriter batch class.csv --out graded/ --jobs 2
    robowriter batch class.csv --out graded/ --rubric examples/rubric.toml
    robowriter view plane_text --text "Hi"
    robowriter fonts fetch
    robowriter fonts fetch --from hanzi-writer-data-2.0.1.tgz
    robowriter fonts list
"""

import argparse
import signal
import sys

from robowriter_dmc import checked
from robowriter_dmc import options
from robowriter_dmc import runner
from robowriter_dmc import suite
from robowriter_dmc.control import policies
from robowriter_dmc.grading import batch as batch_lib
from robowriter_dmc.grading import bundle
from robowriter_dmc.grading import gallery
from robowriter_dmc.grading import policy_process
from robowriter_dmc.grading import report as report_lib
from robowriter_dmc.grading import roster as roster_lib
from robowriter_dmc.grading import rubric as rubric_lib
from robowriter_dmc.grading import sandbox as sandbox_lib
from robowriter_dmc.planning import glyphs
from robowriter_dmc.planning.glyphs import hanzi
from robowriter_dmc.rendering import viewer

_RUBRIC_HELP = ("the course's rubric: each check's limit and points, checks left out not judged "
                "(TOML; docs/grading.md)")


def _parse(argv):
  parser = argparse.ArgumentParser(prog="robowriter", description=__doc__.splitlines()[0])
  commands = parser.add_subparsers(dest="command", required=True)
  tasks = commands.add_parser("tasks", help="list the tasks, or the options one takes")
  tasks.add_argument("task", nargs="?", help="a task: list its options, their ranges and defaults")
  fonts = commands.add_parser("fonts", help="the glyph sources")
  fonts.add_argument("action", choices=("fetch", "list"),
                     help="fetch: download Make Me a Hanzi's data; list: the font names")
  fonts.add_argument("--from", dest="tarball", metavar=hanzi.TARBALL_NAME,
                     help="fetch: install the data from this npm tarball, downloaded once "
                          f"(`npm pack {hanzi.PACKAGE}@{hanzi.VERSION}`), not with npm; it must "
                          "match the pinned sha512")
  run = commands.add_parser("run", help="run one task to its end and export the results")
  run.add_argument("task", help=f"one of {', '.join(suite.ALL_TASKS)}")
  options.add_arguments(run)
  run.add_argument("--policy", metavar="MODULE:FUNCTION",
                   help="drive the arm with a policy (the external mode): FUNCTION(env) returns "
                        "timestep -> joint velocities; MODULE is importable or a .py file "
                        "(e.g. robowriter_dmc.control.policies:builtin)")
  run.add_argument("--sandbox", choices=sandbox_lib.SANDBOXES,
                   help="where --policy runs: strict (bubblewrap: no network, no files but its "
                        "own; the default where it starts), process (a process of its own with "
                        "limits; the default elsewhere) or none (imported here: your own quick "
                        "runs only)")
  run.add_argument("--limits", metavar="NAME=VALUE,...",
                   help="the policy's limits, e.g. step_timeout_s=1,address_space_bytes=1e9 "
                        f"(defaults: {sandbox_lib.Limits().to_text()})")
  run.add_argument("--seed", type=int, default=0,
                   help="the environment's random seed (default 0): the same seed, the same run")
  run.add_argument("--out", default="out", help="folder for the results (default: out)")
  run.add_argument("--cameras",
                   help="comma-separated cameras to take pictures with, the first also the "
                        "video's (default: top_down,overview, and a bottle's or a mesh's own "
                        "close-up of its label: first where the text is written level)")
  run.add_argument("--image-size", default="1280x960", help="pictures' WIDTHxHEIGHT in pixels")
  run.add_argument("--video-size", default="640x480",
                   help="the video's WIDTHxHEIGHT in pixels (default 640x480)")
  run.add_argument("--video", action="store_true",
                   help="also write a video of the run (TASK.mp4, the first camera)")
  run.add_argument("--fps", type=float, default=30.0, help="video frames per second (default 30)")
  run.add_argument("--speed", type=float, default=1.0,
                   help="video playback speed: 2 plays twice as fast as it happened (default 1)")
  run.add_argument("--quiet", action="store_true", help="no progress bar")
  run.add_argument("--rubric", metavar="RUBRIC.toml", help=_RUBRIC_HELP)
  batch = commands.add_parser("batch", help="run a class's roster: a bundle per row, "
                              "DIR/summary.csv and the gallery DIR/index.html")
  batch.add_argument("roster", help="CSV with a header: id,task and any of "
                     f"{','.join(roster_lib.COLUMNS[2:])}")
  batch.add_argument("--out", required=True, metavar="DIR", help="folder for the results")
  batch.add_argument("--jobs", type=int, default=1, help="rows at once on this machine (default 1)")
  batch.add_argument("--row-timeout", type=float, default=batch_lib.DEFAULT_ROW_TIMEOUT_S,
                     metavar="SECONDS", help="wall-clock limit of a row (default 600)")
  batch.add_argument("--no-video", action="store_true", help="no videos (faster)")
  batch.add_argument("--dask", metavar="ADDRESS",
                     help="run the rows on this Dask scheduler (e.g. tcp://10.0.0.5:8786)")
  batch.add_argument("--sandbox", choices=sandbox_lib.SANDBOXES,
                     help="where the rows' policies run (as run's --sandbox); none only with "
                          "--trust-policies")
  batch.add_argument("--limits", metavar="NAME=VALUE,...",
                     help="each row's policy's limits (as run's --limits)")
  batch.add_argument("--trust-policies", action="store_true",
                     help="allow --sandbox none: the policies are imported into the grading "
                          "processes and can change their own grades")
  batch.add_argument("--quiet", action="store_true", help="no progress bar")
  batch.add_argument("--rubric", metavar="RUBRIC.toml", help=_RUBRIC_HELP)
  view = commands.add_parser("view", help="watch a task being written, live, in a window")
  view.add_argument("task", help=f"one of {', '.join(suite.ALL_TASKS)}")
  options.add_arguments(view)
  view.add_argument("--policy", metavar="MODULE:FUNCTION",
                    help="drive the arm with a policy (the external mode), as in `run`; it is "
                         "imported here: your own policies only")
  view.add_argument("--speed", type=float, default=1.0,
                    help="playback speed: 2 writes twice as fast as real time (default 1)")
  view.add_argument("--close-at-end", action="store_true",
                    help="close the window when the episode ends (default: wait for you to)")
  view.add_argument("--hold-s", type=float, default=0.0, metavar="SECONDS",
                    help="with --close-at-end, show the last frame this long first (default 0)")
  return parser.parse_args(argv)


def _task_kwargs(args):
  """The task's options from the command line; a policy drives the arm in the external mode."""
  kwargs = options.task_kwargs(args)
  if args.policy:
    kwargs["controller"] = "external"
  return kwargs


def _size(flag, text):
  """(width, height) from "WIDTHxHEIGHT", or a ValueError that names the flag."""
  try:
    width, height = (int(n) for n in text.lower().split("x"))
  except ValueError:
    width = height = 0
  if not (16 <= width <= 4096 and 16 <= height <= 4096):
    raise ValueError(f"{flag} takes WIDTHxHEIGHT in pixels (16 to 4096), e.g. 640x480, "
                     f"got {text!r}")
  return width, height


def _tasks(task_name):
  if task_name is None:
    for name in suite.ALL_TASKS:
      print(f"{name:12s} {suite.SUITE[name].__doc__.splitlines()[0]}")
    return 0
  if task_name not in suite.ALL_TASKS:
    print(f"robowriter: unknown task {task_name!r}; the tasks are {', '.join(suite.ALL_TASKS)}",
          file=sys.stderr)
    return 2
  print(suite.SUITE[task_name].__doc__)
  return 0


def _fonts(action, tarball):
  if action == "list":
    if tarball is not None:
      print("robowriter: --from goes with `fonts fetch`", file=sys.stderr)
      return 2
    print("\n".join(glyphs.font_names()))
    return 0
  try:
    folder = hanzi.fetch(tarball=tarball)
  except ValueError as error:  # no such tarball
    print(f"robowriter: {error}", file=sys.stderr)
    return 2
  except RuntimeError as error:  # npm failed, or the data is not the pinned data
    print(f"robowriter: {error}", file=sys.stderr)
    return 1
  print(f"Make Me a Hanzi data ({hanzi.PACKAGE} {hanzi.VERSION}) is in {folder}")
  return 0


def main(argv=None):
  args = _parse(sys.argv[1:] if argv is None else argv)
  if args.command == "tasks":
    return _tasks(args.task)
  if args.command == "fonts":
    return _fonts(args.action, args.tarball)
  if args.command == "batch":
    return _batch(args)
  if args.command == "view":
    return _view(args)
  return _run(args)


def _view(args):
  """`robowriter view`: 0 when done, 2 on bad input or without a display."""
  try:
    viewer.check_playback(args.speed, args.hold_s)
    if args.task not in suite.ALL_TASKS:
      raise ValueError(f"unknown task {args.task!r}; the tasks are {', '.join(suite.ALL_TASKS)}")
    viewer.require_display()
    make_policy = policies.load_policy(args.policy) if args.policy else None
    env = suite.load(args.task, task_kwargs=_task_kwargs(args))
    policy = make_policy(env) if make_policy else None
  except (ValueError, TypeError) as error:  # NoDisplayError is neither
    print(f"robowriter: {error}", file=sys.stderr)
    return 2
  except viewer.NoDisplayError as error:
    return _no_display(args.task, error)
  try:  # a policy's own errors end in a traceback, as in `run`
    run = viewer.watch(env, policy, speed=args.speed, close_at_end=args.close_at_end,
                       hold_s=args.hold_s)
  except viewer.NoDisplayError as error:
    return _no_display(args.task, error)
  except KeyboardInterrupt:
    return 130
  if run is not None and run.fault:
    print(f"robowriter: the episode ended early: {run.fault}", file=sys.stderr)
  return 0


def _no_display(task, error):
  print(f"robowriter: {error}; run it on a virtual one: {viewer.XVFB_COMMAND} robowriter view "
        f"{task} ..., or make a video instead: robowriter run {task} --video", file=sys.stderr)
  return 2


def _batch(args):
  # A batch stopped with SIGTERM stops its rows too and leaves whole files only.
  signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
  try:
    rubric = rubric_lib.read(args.rubric) if args.rubric else None
    rows = roster_lib.read(args.roster)
    choice = sandbox_lib.choose(args.sandbox)
    limits = sandbox_lib.Limits.parse(args.limits)
    if choice.warning and any(row.policy for row in rows):
      print(f"robowriter: warning: {choice.warning}", file=sys.stderr)
    results = batch_lib.run(rows, args.out, jobs=args.jobs, row_timeout_s=args.row_timeout,
                            video=not args.no_video, dask_address=args.dask, quiet=args.quiet,
                            sandbox=choice.mode, trust_policies=args.trust_policies,
                            limits=limits,
                            rubric=rubric)
  except ValueError as error:
    print(f"robowriter: {error}", file=sys.stderr)
    return 2
  for result in results:
    if not result.passed:
      print(f"robowriter: {result.id or '(no id)'}: {result.status}"
            + (f": {result.error}" if result.error else ""), file=sys.stderr)
  print(f"{gallery.counts(results)}; see {args.out}/summary.csv and {args.out}/index.html")
  return 0 if all(r.passed for r in results) else 1


def _run(args):
  cameras = None if args.cameras is None else [
      c.strip() for c in args.cameras.split(",") if c.strip()]
  try:
    image_size = _size("--image-size", args.image_size)
    video_size = _size("--video-size", args.video_size)
    if not (args.fps > 0 and args.speed > 0):
      raise ValueError(f"--fps and --speed must be positive, got {args.fps} and {args.speed}")
    rubric = rubric_lib.read(args.rubric) if args.rubric else None
    sandbox = source = None
    if args.policy:
      source = policy_process.PolicySource.read(args.policy)
      choice = sandbox_lib.choose(args.sandbox)
      if choice.warning:
        print(f"robowriter: warning: {choice.warning}", file=sys.stderr)
      sandbox = choice.mode
    limits = sandbox_lib.Limits.parse(args.limits)
    seed = checked.seed(args.seed)
    env = suite.load(args.task, task_kwargs=dict(_task_kwargs(args), random=seed))
    if cameras is not None:
      bundle.check_cameras(env, cameras)
  except (ValueError, TypeError) as error:
    print(f"robowriter: {error}", file=sys.stderr)
    return 2
  try:
    result = bundle.write(env, args.task, args.out, source,
                          report_extra=dict(task_kwargs=_task_kwargs(args), policy=args.policy),
                          task_kwargs=_task_kwargs(args), seed=seed, sandbox=sandbox,
                          limits=limits,
                          cameras=cameras, image_size=image_size, video=args.video,
                          video_size=video_size, fps=args.fps, speed=args.speed,
                          progress=not args.quiet, rubric=rubric)
  except runner.PolicyFault as fault:  # before the episode: no files are written
    print(f"robowriter: the policy did not start: {fault}", file=sys.stderr)
    return 2
  finally:
    # Its renderers' GL contexts freed here, on this thread: left to the garbage collector,
    # they may be freed on another thread (a page server's), where EGL refuses them.
    env.close()
  figures, grade, run = result.report.figures, result.report.grade, result.run
  print(f"{args.task}: wrote {', '.join(result.files)}")
  print(f"  simulated {figures.simulated_time_s:.1f} s in {run.wall_s:.1f} s wall; pen down: "
        f"{figures.pen_down_surface_error_max_mm:.3f} mm max off the surface, "
        f"{figures.pen_down_line_error_rms_mm:.3f} mm RMS from the planned line")
  if figures.pen_up_travel_m is not None:
    print(f"  {report_lib.travel_words(figures)}")
  if figures.hand_strokes is not None:
    print(f"  a recorded hand: {report_lib.hand_words(figures)}")
  if run.fault:
    print(f"robowriter: the episode ended early: {run.fault}", file=sys.stderr)
  elif not run.terminated:
    print("robowriter: the episode hit its time limit before the arm was back and still",
          file=sys.stderr)
  failed = [c for c in grade.checks if not c.passed]
  for check in failed:
    measured = ("" if check.limit is None else ": not measured" if check.measured is None
                else f": measured {check.measured:.4g} {check.unit}, limit {check.limit:g}")
    print(f"robowriter: FAILED {check.name} ({check.description}){measured}", file=sys.stderr)
  print(f"  {len(grade.checks) - len(failed)}/{len(grade.checks)} checks passed, "
        f"{grade.score:g}/{grade.max_score:g} points")
  return 0 if grade.passed else 1


if __name__ == "__main__":
  sys.exit(main())
