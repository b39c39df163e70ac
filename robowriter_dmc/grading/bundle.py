"""One run, one bundle: everything an instructor grades a run from, in one folder.

`write(env, task_name, out_dir)` runs the episode (with the environment's
own controller or a policy) and writes, for a task named TASK:

- TASK.png (and TASK_CAMERA.png for each further camera): the scene at the end;
- TASK.mp4 (with `video=True`): the run, ink appearing as it is written;
- TASK_paper.png: the ink over the planned strokes, seen from above;
- TASK_joints.png: joint angles, speeds and accelerations against time;
- TASK_trajectory.npz: the per-step arrays;
- TASK_report.json: the figures, a check per requirement, `passed`, the score, and the
  run's provenance (the code, the policy's SHA-256, the kwargs, the seed,
  the sandbox and its limits);
- results.json: the checks as Gradescope's autograder results;
- TASK_policy_output.txt: what a named policy printed (its first MB);
- TASK.html: all of it on one page.

`file_name(TASK, role)` names each (and the batch's row.json); the report is
a `Report`, whose `to_json()` is TASK_report.json. `robowriter run` is `write`
on the command line.
"""

import dataclasses
import os
from typing import Optional

from robowriter_dmc import runner
from robowriter_dmc.control.policies import loading
from robowriter_dmc.grading import checks as checks_lib
from robowriter_dmc.grading import gradescope
from robowriter_dmc.grading import page
from robowriter_dmc.grading import policy_process
from robowriter_dmc.grading import provenance
from robowriter_dmc.grading import report as report_lib
from robowriter_dmc.grading import sandbox as sandbox_lib
from robowriter_dmc.grading import trajectory
from robowriter_dmc.rendering import files as files_lib
from robowriter_dmc.rendering import joint_plot
from robowriter_dmc.rendering import paper
from robowriter_dmc.rendering import render
from robowriter_dmc.rendering import video as video_lib

DEFAULT_CAMERAS = ("top_down", "overview")
# A prop's own camera on its label ("bottle/close_up", "mesh/close_up") ends with this.
_CLOSE_UP = "/close_up"

# A bundle's files by role, for a task named TASK: what follows TASK in the name, or the whole
# name of a file named the same for every task.
_SUFFIXES = {"picture": ".png", "video": ".mp4", "paper": "_paper.png", "joints": "_joints.png",
             "trajectory": "_trajectory.npz", "report": "_report.json",
             "policy_output": "_policy_output.txt", "page": ".html"}
_NAMES = {"results": gradescope.RESULTS_FILE,  # Gradescope's name
          "row": "row.json"}  # the batch's row result (grading.batch)


def file_name(task_name, role, camera=None):
  """The name of one of a bundle's files, in its folder.

  Args:
    task_name: the task's name, the files' stem.
    role: "picture", "video", "paper", "joints", "trajectory", "report",
      "policy_output", "page", "results" or "row".
    camera: for a picture of a further camera (not the first), its name.

  Raises:
    ValueError: an unknown role, or a camera for a role other than "picture".
  """
  if role not in _SUFFIXES and role not in _NAMES:
    raise ValueError(f"a bundle has no file {role!r}; its files are "
                     f"{', '.join([*_SUFFIXES, *_NAMES])}")
  if camera is not None:
    if role != "picture":
      raise ValueError(f"only a picture is per camera, got the camera {camera!r} for {role!r}")
    return f"{task_name}_{camera.replace('/', '_')}.png"  # a prop's camera: one file, no folder
  return _NAMES[role] if role in _NAMES else task_name + _SUFFIXES[role]


@dataclasses.dataclass(frozen=True)
class PolicyOutput:
  """What a named policy printed, as its report has it.

  Attributes:
    file: the file it is kept in, beside the report.
    bytes: how much it printed.
    kept_bytes: how much of it the file keeps.
  """
  file: str
  bytes: int
  kept_bytes: int


@dataclasses.dataclass(frozen=True)
class RubricFile:
  """The rubric a run was graded by, as its report has it.

  Attributes:
    path: the file, an absolute path.
    sha256: its content's digest.
  """
  path: str
  sha256: str


# A report's own entries (its figures' and its grade's among them): all but its extra ones.
_OWN_KEYS = frozenset({"task", "terminated", "policy_output", "provenance", "rubric",
                       *checks_lib.Grade(()).to_json(),
                       *(field.name for field in dataclasses.fields(report_lib.Figures))})


@dataclasses.dataclass(frozen=True)
class Report:
  """A run's report, as TASK_report.json has it.

  Attributes:
    task: the task's name.
    extra: the entries the caller put first (`robowriter run`: task_kwargs
      and policy), JSON-ready.
    figures: the episode's `report.Figures`.
    terminated: whether the episode ended back at the start (True) or at
      its time limit (False).
    grade: the run's `checks.Grade`.
    provenance: what graded it (`provenance.Provenance`).
    policy_output: a named policy's `PolicyOutput`, or None.
    rubric: the `RubricFile` it was graded by, or None for the brief's limits.

  Raises:
    ValueError: an entry of `extra` has the name of one of the report's own.
  """
  task: str
  extra: dict
  figures: report_lib.Figures
  terminated: Optional[bool]
  grade: checks_lib.Grade
  provenance: provenance.Provenance
  policy_output: Optional[PolicyOutput] = None
  rubric: Optional[RubricFile] = None

  def __post_init__(self):
    clashing = sorted(set(self.extra) & _OWN_KEYS)
    if clashing:
      raise ValueError(f"the report's extra entries {clashing} have the names of its own")

  @property
  def passed(self):
    """Whether every check passed."""
    return self.grade.passed

  def to_json(self):
    """The report, a JSON-ready dict in TASK_report.json's order.

    task, the extra entries, the figures, terminated, the grade, then
    policy_output (a named policy's), provenance and rubric (with one).
    """
    data = dict(task=self.task, **self.extra, **self.figures.to_json(),
                terminated=self.terminated, **self.grade.to_json())
    if self.policy_output is not None:
      data["policy_output"] = dataclasses.asdict(self.policy_output)
    data["provenance"] = self.provenance.as_dict()
    if self.rubric is not None:
      data["rubric"] = dataclasses.asdict(self.rubric)
    return data

  @classmethod
  def from_json(cls, data):
    """The report of a TASK_report.json read back (`to_json()`'s dict).

    Raises:
      KeyError: an entry every report has is missing.
    """
    return cls(task=data["task"], extra={k: v for k, v in data.items() if k not in _OWN_KEYS},
               figures=report_lib.Figures.from_json(data), terminated=data["terminated"],
               grade=checks_lib.Grade.from_json(data),
               provenance=provenance.Provenance(**data["provenance"]),
               policy_output=(PolicyOutput(**data["policy_output"]) if "policy_output" in data
                              else None),
               rubric=RubricFile(**data["rubric"]) if "rubric" in data else None)


@dataclasses.dataclass(frozen=True)
class Bundle:
  """What `write` made.

  Attributes:
    report: the `Report`, as written to TASK_report.json.
    files: the paths written, the picture first.
    run: the episode's `runner.Run`.
  """
  report: Report
  files: list
  run: runner.Run

  @property
  def passed(self):
    return self.report.passed


def default_cameras(env):
  """The cameras a bundle pictures with by default: `DEFAULT_CAMERAS`, and a prop's close-up.

  A bottle's or a mesh's own camera on its label comes after them, or first
  (the main picture, and the video's) where the text is written level: from
  above, a standing label is seen edge-on.
  """
  model = env.physics.model
  close_ups = [name for name in (model.id2name(i, "camera") for i in range(model.ncam))
               if name.endswith(_CLOSE_UP)]
  projection = getattr(env.task.surface, "projection", None)
  if projection is not None and not projection.is_down:
    return (*close_ups, *DEFAULT_CAMERAS)
  return (*DEFAULT_CAMERAS, *close_ups)


def check_cameras(env, cameras):
  """Raises ValueError unless `cameras` is a non-empty list of the model's camera names."""
  model = env.physics.model
  known = [model.id2name(i, "camera") for i in range(model.ncam)]
  unknown = [c for c in cameras if c not in known]
  if unknown or not cameras:
    raise ValueError(f"unknown camera(s) {unknown}; the cameras are {', '.join(known)}")


def write(env, task_name, out_dir, policy=None, *, report_extra=None, task_kwargs=None,
          seed=None, sandbox=None, limits=None, cameras=None, image_size=(1280, 960),
          video=False, video_size=(640, 480), fps=30.0, speed=1.0, progress=False,
          rubric=None):
  """Runs an episode of `env` and writes its bundle into `out_dir`.

  Args:
    env: a robowriter environment (from `suite.load`), not yet run.
    task_name: its task's name; the files' stem.
    out_dir: the folder to write into (made if missing).
    policy: None for the environment's own controller; a function
      `timestep -> action` for the external mode, called here (your own
      code); or a student's policy named "FILE.py:FUNCTION" or
      "MODULE:FUNCTION" (or its `policy_process.PolicySource`), run in a
      process of its own (`policy_process`) in `sandbox`, never imported
      here. Its printed output, as kept, is
      written to TASK_policy_output.txt.
    report_extra: entries put first in the report (e.g. the task's kwargs).
    task_kwargs: the kwargs `env` was loaded with (without `random`): the
      report's provenance, and the mirror a named policy is handed.
      Required with a named policy.
    seed: the int seed `env` was loaded with; required with a named policy.
    sandbox: a named policy's sandbox, one of `sandbox.SANDBOXES`; None
      for the default (`sandbox.choose`).
    limits: a named policy's `sandbox.Limits`; None for the defaults.
    cameras: camera names for the pictures; the first also films the video.
      None for `default_cameras`.
    image_size: the pictures' (width, height), pixels.
    video: whether to write TASK.mp4.
    video_size: the video's (width, height), pixels.
    fps: video frames per second.
    speed: video playback speed (2 plays twice as fast as it happened).
    progress: show a progress bar over the episode.
    rubric: a `rubric.Rubric` (the course's limits and points), or None for
      the brief's limits at a point each.

  Returns:
    A `Bundle`.
  """
  cameras = list(default_cameras(env) if cameras is None else cameras)
  check_cameras(env, cameras)
  if not (fps > 0 and speed > 0):
    raise ValueError(f"fps and speed must be positive, got {fps} and {speed}")
  def path_of(role, camera=None):
    return os.path.join(out_dir, file_name(task_name, role, camera))

  written = []
  # Who runs the policy: none (the built-in controller), this process, or a confined one.
  source = policy_process.PolicySource.read(policy) if isinstance(policy, str) else (
      policy if isinstance(policy, policy_process.PolicySource) else None)
  mode = None if policy is None else sandbox_lib.choose(sandbox).mode if source else "none"
  confined = mode in ("strict", "process")
  if confined:
    if task_kwargs is None or seed is None:
      raise ValueError("a named policy runs on a mirror of the environment: pass the task_kwargs "
                       "and the seed the environment was loaded with")
    limits = limits or sandbox_lib.Limits()
    policy = policy_process.PolicyProcess(source, env, task_name, task_kwargs, seed, mode, limits)
  elif source:  # the sandbox "none": imported here, for a student's own quick runs
    policy = loading.load_policy(source.spec)(env)
  try:
    if video:
      run = _run_with_video(env, policy, path_of("video"), cameras[0], video_size, fps, speed,
                            progress)
      written.append(path_of("video"))
    else:
      run = runner.run_episode(env, policy, progress=progress)
  finally:
    if confined:
      policy.close()
  figures = report_lib.evaluate(env.task, wall_time_s=run.wall_s)
  ink = render.InkTrail(env.task.surface)  # one for every picture: made once from the record
  for number, camera in enumerate(cameras):
    path = path_of("picture", None if number == 0 else camera)
    files_lib.save_image(render.render_task(env, camera, *image_size, ink=ink), path)
    written.insert(number, path)
  paper.plot(env.task, path_of("paper"))
  joint_plot.plot(env.task, path_of("joints"),
                  title=f"{task_name}: joint angles, speeds and accelerations")
  trajectory.save(env.task, path_of("trajectory"))
  checks = checks_lib.check_episode(env.task, task_name, run.terminated, rubric, figures)
  policy_output = None
  if confined:
    output, total_bytes = policy.output
    files_lib.save_text(output, path_of("policy_output"))
    written.append(path_of("policy_output"))
    policy_output = PolicyOutput(file_name(task_name, "policy_output"), total_bytes,
                                 len(output.encode()))
  run_report = Report(
      task=task_name, extra=dict(report_extra or {}), figures=figures, terminated=run.terminated,
      grade=checks_lib.Grade(tuple(checks)), policy_output=policy_output,
      provenance=provenance.of_run(
          task_name, task_kwargs or {}, seed, policy=source.spec if source else None,
          policy_sha256=source.sha256 if source else None, sandbox=mode,
          limits=limits.as_dict() if confined else None),
      rubric=None if rubric is None else RubricFile(rubric.path, rubric.sha256))
  # Before the report: a row whose report is there has its results too.
  written.append(gradescope.save(gradescope.results(task_name, checks, run.fault), out_dir))
  files_lib.save_json(run_report.to_json(), path_of("report"))
  linked = ("picture", "paper", "joints", "report", "trajectory", "policy_output",
            *(["video"] if video else []))
  page.write(path_of("page"), task_name, run_report,
             {role: file_name(task_name, role) for role in linked})
  written += [path_of(role) for role in ("paper", "joints", "trajectory", "report", "page")]
  return Bundle(run_report, written, run)


def _run_with_video(env, policy, path, camera, size, fps, speed, progress):
  """Runs the episode, taking a frame (with the ink so far) every 1/fps of playback."""
  stride = max(1, int(round(speed / (fps * env.control_timestep()))))
  frames = []  # (renderer, ink trail), made at the first frame: the reset builds the physics
  with video_lib.VideoWriter(path, fps) as video:
    def frame(env_):
      if not frames:
        frames.append((render.Renderer(env_.physics, camera, *size, fast=True),
                       render.InkTrail(env_.task.surface)))
      renderer, trail = frames[0]
      trail.update(env_.task)
      video.append(renderer.render(trail))
    try:
      return runner.run_episode(env, policy, progress=progress, every_step=frame, stride=stride)
    finally:
      for renderer, _ in frames:
        renderer.close()
