"""The `robowriter` command line: list the tasks, run one and export its results, fetch font data.

    robowriter tasks
    robowriter run sphere_text --text "Hello" --out out/
    robowriter run plane_text --policy my_controller.py:make_policy
    robowriter fonts fetch
    robowriter fonts list
"""

import argparse
import os
import sys

from robowriter_dmc import glyphs
from robowriter_dmc import policies
from robowriter_dmc import render
from robowriter_dmc import runner
from robowriter_dmc import suite
from robowriter_dmc.glyphs import hanzi
from robowriter_dmc.grading import checks as checks_lib
from robowriter_dmc.grading import export
from robowriter_dmc.grading import joints
from robowriter_dmc.grading import page
from robowriter_dmc.grading import report
from robowriter_dmc.grading import trajectory


def _parse(argv):
  parser = argparse.ArgumentParser(prog="robowriter", description=__doc__.splitlines()[0])
  commands = parser.add_subparsers(dest="command", required=True)
  commands.add_parser("tasks", help="list the tasks")
  fonts = commands.add_parser("fonts", help="the glyph sources")
  fonts.add_argument("action", choices=("fetch", "list"),
                     help="fetch: download Make Me a Hanzi's data; list: the font names")
  run = commands.add_parser("run", help="run one task to its end and export the results")
  run.add_argument("task", help=f"one of {', '.join(suite.ALL_TASKS)}")
  run.add_argument("--text", help="what to write (the *_text tasks)")
  run.add_argument("--name", help="the Chinese name (the *_name tasks)")
  run.add_argument("--pinyin", help="the pinyin (the *_name tasks)")
  run.add_argument("--student-id", help="the student ID (the *_name tasks)")
  run.add_argument("--radius", type=float, help="sphere radius, m (sphere tasks)")
  run.add_argument("--convex", action="store_true", help="write on the outside of the ball")
  run.add_argument("--timing", help="time law (default: the task's)")
  run.add_argument("--font", help="Latin font: hershey:NAME or grid (default: hershey:futural)")
  run.add_argument("--height", type=float, help="cap height, m (default: as large as fits)")
  run.add_argument("--wrap", action="store_true", help="break long lines at spaces")
  run.add_argument("--policy", metavar="MODULE:FUNCTION",
                   help="drive the arm with a policy (the external mode): FUNCTION(env) returns "
                        "timestep -> joint velocities; MODULE is importable or a .py file "
                        "(e.g. robowriter_dmc.policies:builtin)")
  run.add_argument("--out", default="out", help="folder for the results (default: out)")
  run.add_argument("--cameras", default="top_down,overview",
                   help="comma-separated cameras to take pictures with (default: top_down,overview)")
  run.add_argument("--image-size", default="1280x960", help="pictures' WIDTHxHEIGHT in pixels")
  run.add_argument("--video-size", default="640x480",
                   help="the video's WIDTHxHEIGHT in pixels (default 640x480)")
  run.add_argument("--video", action="store_true",
                   help="also write a video of the run (TASK.mp4, the first camera)")
  run.add_argument("--fps", type=float, default=30.0, help="video frames per second (default 30)")
  run.add_argument("--speed", type=float, default=1.0,
                   help="video playback speed: 2 plays twice as fast as it happened (default 1)")
  run.add_argument("--quiet", action="store_true", help="no progress bar")
  return parser.parse_args(argv)


def _task_kwargs(args):
  keys = dict(text=args.text, name=args.name, pinyin=args.pinyin, student_id=args.student_id,
              radius=args.radius, timing=args.timing, convex=args.convex or None, font=args.font,
              height=args.height, wrap=args.wrap or None,
              controller="external" if args.policy else None)
  return {k: v for k, v in keys.items() if v is not None}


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


def _run_with_video(env, policy, path, camera, width, height, fps, speed, progress):
  """Runs the episode, taking a frame (with the ink so far) every 1/fps of playback."""
  stride = max(1, int(round(speed / (fps * env.control_timestep()))))
  renderers = []  # made at the first frame: the reset builds the episode's physics
  with export.VideoWriter(path, fps) as video:
    def frame(env_):
      if not renderers:
        renderers.append(render.Renderer(env_.physics, camera, width, height, fast=True))
      ink = render.ink_segments(env_.task.ink_polylines(), env_.task.surface)
      video.append(renderers[0].render(ink))
    try:
      return runner.run_episode(env, policy, progress=progress, every_step=frame, stride=stride)
    finally:
      for renderer in renderers:
        renderer.close()


def _fonts(action):
  if action == "list":
    print("\n".join(glyphs.font_names()))
    return 0
  try:
    folder = hanzi.fetch()
  except RuntimeError as error:
    print(f"robowriter: {error}", file=sys.stderr)
    return 1
  print(f"Make Me a Hanzi data ({hanzi.PACKAGE} {hanzi.VERSION}) is in {folder}")
  return 0


def main(argv=None):
  args = _parse(sys.argv[1:] if argv is None else argv)
  if args.command == "tasks":
    for name in suite.ALL_TASKS:
      print(f"{name:12s} {suite.SUITE[name].__doc__.splitlines()[0]}")
    return 0
  if args.command == "fonts":
    return _fonts(args.action)
  cameras = [c.strip() for c in args.cameras.split(",") if c.strip()]
  try:
    width, height = _size("--image-size", args.image_size)
    video_size = _size("--video-size", args.video_size)
  except ValueError as error:
    print(f"robowriter: {error}", file=sys.stderr)
    return 2
  try:
    if not (args.fps > 0 and args.speed > 0):
      raise ValueError(f"--fps and --speed must be positive, got {args.fps} and {args.speed}")
    make_policy = policies.load_policy(args.policy) if args.policy else None
    env = suite.load(args.task, task_kwargs=_task_kwargs(args))
    model = env.physics.model
    known = [model.id2name(i, "camera") for i in range(model.ncam)]
    unknown = [c for c in cameras if c not in known]
    if unknown or not cameras:
      raise ValueError(f"unknown camera(s) {unknown}; the cameras are {', '.join(known)}")
    policy = make_policy(env) if make_policy else None
  except (ValueError, TypeError) as error:
    print(f"robowriter: {error}", file=sys.stderr)
    return 2
  stem = os.path.join(args.out, args.task)
  written = []
  if args.video:
    run = _run_with_video(env, policy, stem + ".mp4", cameras[0], *video_size, args.fps,
                          args.speed, progress=not args.quiet)
    written.append(stem + ".mp4")
  else:
    run = runner.run_episode(env, policy, progress=not args.quiet)
  figures = report.evaluate(env.task, wall_time_s=run.wall_s)
  for number, camera in enumerate(cameras):
    path = f"{stem}.png" if number == 0 else f"{stem}_{camera}.png"
    export.save_image(render.render_task(env, camera, width, height), path)
    written.append(path)
  export.plot_paper(env.task, stem + "_paper.png")
  joints.plot(env.task, stem + "_joints.png",
              title=f"{args.task}: joint angles, speeds and accelerations")
  trajectory.save(env.task, stem + "_trajectory.npz")
  grading = checks_lib.summary(checks_lib.check_episode(env.task, args.task, run.terminated))
  report_dict = dict(task=args.task, task_kwargs=_task_kwargs(args), policy=args.policy,
                     **figures, **grading)
  export.save_json(report_dict, stem + "_report.json")
  name = args.task
  page.write(stem + ".html", args.task, report_dict,
             dict(picture=name + ".png", paper=name + "_paper.png", joints=name + "_joints.png",
                  report=name + "_report.json", trajectory=name + "_trajectory.npz",
                  **({"video": name + ".mp4"} if args.video else {})))
  written += [stem + "_paper.png", stem + "_joints.png", stem + "_trajectory.npz",
              stem + "_report.json", stem + ".html"]
  print(f"{args.task}: wrote {', '.join(written)}")
  print(f"  simulated {figures['simulated_time_s']:.1f} s in {run.wall_s:.1f} s wall; pen down: "
        f"{figures['pen_down_surface_error_max_mm']:.3f} mm max off the surface, "
        f"{figures['pen_down_line_error_rms_mm']:.3f} mm RMS from the planned line")
  if run.fault:
    print(f"robowriter: the episode ended early: {run.fault}", file=sys.stderr)
  elif not run.terminated:
    print("robowriter: the episode hit its time limit before the arm was back and still",
          file=sys.stderr)
  failed = [c for c in grading["checks"] if not c["passed"]]
  for check in failed:
    measured = ("" if check["limit"] is None else
                f": measured {check['measured']:.4g} {check['unit']}, limit {check['limit']:g}")
    print(f"robowriter: FAILED {check['name']} ({check['description']}){measured}",
          file=sys.stderr)
  print(f"  {len(grading['checks']) - len(failed)}/{len(grading['checks'])} checks passed")
  return 0 if grading["passed"] else 1


if __name__ == "__main__":
  sys.exit(main())
