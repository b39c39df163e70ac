"""Every task option, once: its type, range, unit, default, help, and which tasks take it.

`OPTIONS` is the table. From it come the suite's checks of a task's keyword
arguments and their error messages (`settings.check`, into a
`settings.TaskSettings`), the help
text (`help_text`), the command line's task flags for `robowriter run` and
`view` (`add_arguments`, `task_kwargs`) and the roster's columns for
`robowriter batch` (`Option.from_text`, `Option.arguments`). Adding an
option is one entry here, and its use in the task.

A check returns the value in its canonical type, or raises a `ValueError`
that names the option, the value it got and what it accepts. A flag takes a
`bool` only (`convex="no"` is an error, not True); a number is a real `int`
or `float` (not a `bool`, not a string), finite and in its range.
"""

import argparse
import dataclasses
import math
import os
from typing import Optional

from robowriter_dmc import checked
from robowriter_dmc.planning import layout
from robowriter_dmc.planning import plan

# What a value is. NUMBERS is a tuple of numbers (the surface offset); a MESH is a mesh
# file's path, or a `trimesh.Trimesh` already read.
FLAG, NUMBER, CHOICE, TEXT, NUMBERS, MESH = "flag", "number", "choice", "text", "numbers", "mesh"
# The task families, by the suite's tags: what is written, and on what.
NAME, TEXT_TASKS, DRAWING, HANDWRITING = "name", "text", "drawing", "handwriting"
PLANE, SPHERE = "plane", "sphere"
_EVERY_TASK = (PLANE, SPHERE, NAME, TEXT_TASKS, DRAWING, HANDWRITING)
# What writes characters: the text's options (the font, the wrap) are theirs.
_LETTERS = (NAME, TEXT_TASKS)
# What is drawn from a document, sized by its height or its width.
_DOCUMENTS = (DRAWING, HANDWRITING)
# The suite's keywords that every task takes besides its options.
SUITE_KEYWORDS = ("random", "time_limit", "environment_kwargs")
# A cell of a roster, or a flag's word: what counts as True or False.
_TRUE_WORDS, _FALSE_WORDS = ("1", "true", "yes", "y"), ("0", "false", "no", "n")

PEN_MODES = ("vertical", "normal", "brush")
CONTROLLERS = ("builtin", "external")
# The course brief's fixed content and test string.
DEFAULT_NAME = "李昂"
DEFAULT_PINYIN = "Li Ang"
DEFAULT_STUDENT_ID = "2025531120"
DEFAULT_TEXT = "Hello World, UR5e!"


@dataclasses.dataclass(frozen=True)
class Option:
  """One task option: one row of `OPTIONS`.

  Attributes:
    name: its keyword in `task_kwargs` (and, with "-" for "_", its flag).
    kind: FLAG, NUMBER, CHOICE, TEXT, NUMBERS or MESH.
    help: what it does, in words, for the help text and the flags.
    default: the value when it is not given (None: the task decides, e.g.
      the cap height that fits).
    low, high: a NUMBER's range; None leaves that side open.
    low_inclusive: whether `low` itself is allowed.
    unit: a NUMBER's unit.
    choices: a CHOICE's checked.
    accepted: a TEXT's accepted values, in words, for its message.
    tasks: the task families that take it (tags: "plane", "sphere",
      "name", "text", "drawing", "handwriting"); a task takes it if it has
      any of them.
    field: its `TaskSettings` attribute (default: `name`).
    timing: a parameter of the timing policy (`TaskSettings.timing_params`).
    on_command_line: whether `run` and `view` have a flag for it (the
      controller follows from `--policy` instead).
    document: a TEXT that takes a file's path or the document itself
      (`checked.document`): a roster's relative path is from the roster's
      folder, and a policy's mirror of the task is handed the document
      (`inlined`).
  """
  name: str
  kind: str
  help: str
  default: object = None
  low: Optional[float] = None
  high: Optional[float] = None
  low_inclusive: bool = True
  unit: str = ""
  choices: tuple = ()
  accepted: str = "a string"
  tasks: tuple = _EVERY_TASK
  field: Optional[str] = None
  timing: bool = False
  on_command_line: bool = True
  document: bool = False

  @property
  def names_a_file(self):
    """Whether a roster's cell for it may be a file's path (a document or a mesh): relative to
    the roster's folder, and the file's contents part of the run's spec."""
    return self.document or self.kind == MESH

  @property
  def flag(self):
    """The command line's flag, e.g. "--pen-force"."""
    return "--" + self.name.replace("_", "-")

  def check(self, value):
    """`value` in its canonical type if this option accepts it, else a ValueError."""
    if self.kind == FLAG:
      return checked.flag(self.name, value)
    if self.kind == NUMBER:
      return checked.real(self.name, value, self.low, self.high, self.low_inclusive, self.unit)
    if self.kind == CHOICE:
      return checked.choice(self.name, value, self.choices)
    if self.kind == TEXT:
      if self.document and isinstance(value, os.PathLike):  # a file's path as a Path
        value = os.fspath(value)
      return checked.string(self.name, value, self.accepted)
    if self.kind == MESH:
      return _mesh(value)
    return value  # NUMBERS: checked with what they move or point (`_surface_offset`, ...)

  def from_text(self, text):
    """The value a command-line word or a roster cell `text` spells, or a ValueError."""
    if self.kind == FLAG:
      if text.lower() in _TRUE_WORDS + _FALSE_WORDS:
        return text.lower() in _TRUE_WORDS
      raise ValueError(f"{self.name} must be one of {'/'.join(_TRUE_WORDS + _FALSE_WORDS)}, "
                       f"got {text!r}")
    if self.kind == NUMBER:
      try:
        return float(text)
      except ValueError:
        raise ValueError(f"{self.name} must be a number, got {text!r}") from None
    if self.kind == NUMBERS:
      try:
        return tuple(float(n) for n in text.split(","))
      except ValueError:
        raise ValueError(f"{self.flag} takes numbers separated by commas, e.g. 0.01,0,0,0.05, "
                         f"got {text!r}") from None
    return text

  def arguments(self, text):
    """The `robowriter run` arguments that pass a roster cell `text` (already checked)."""
    if self.kind == FLAG:  # "no" is said, not left out: a cylinder is convex by default
      return [self.flag if self.from_text(text) else "--no-" + self.flag[2:]]
    return [self.flag, text]

  def takes(self, task_tags):
    """Whether a task with `task_tags` takes this option."""
    return any(tag in task_tags for tag in self.tasks)

  def describe(self):
    """One line of the help text: the option, what it takes, its default, and what it does."""
    if self.kind == NUMBER:
      takes = checked.range_text(self.low, self.high, self.low_inclusive, self.unit)
    elif self.kind == CHOICE:
      takes = " | ".join(repr(c) for c in self.choices)
    else:
      takes = {FLAG: "True | False", TEXT: "a string", NUMBERS: "numbers",
               MESH: "an STL, OBJ or PLY file's path"}[self.kind]
    default = "" if self.default is None else f", default {self.default!r}"
    return f"{self.name} ({takes}{default}): {self.help}"


# The surfaces, and what each takes besides the plane's nothing: its options' defaults (by
# `TaskSettings` field) and its radii, m.
CYLINDER, MESH_SURFACE = "cylinder", "mesh"
SURFACES = (PLANE, SPHERE, CYLINDER, MESH_SURFACE)
SURFACE_DEFAULTS = {
    SPHERE: dict(radius_m=1.3, convex=False),
    # A bottle lying across the desk; its label's length is the bottle's or the mug's
    # (`entities.bottle.label_length_m`).
    CYLINDER: dict(radius_m=0.04, convex=True, axis="x", length_m=None, position=None,
                   project_along=None),
    # A mesh stands on the desk under the writing area's centre, written from above
    # (`entities.mesh_prop.resting_on`); `mesh` is required.
    MESH_SURFACE: dict(mesh=None, mesh_scale=1.0, mesh_yaw_rad=0.0, position=None,
                       project_along=None),
}
RADIUS_RANGES_M = {
    SPHERE: (0.85, 100.0),  # at least the arm's reach, so the area fits on it; a near-plane
    CYLINDER: (0.02, 0.5),  # a test tube's 2 cm (a 1.7 cm band to write in) to a drum's
}
_PEN_FORCE_RANGE_N = (0.2, 1.8)  # the sprung nib's travel holds up to 2 N

OPTIONS = (
    # What is written.
    Option("text", TEXT, "what to write; a newline starts a new line", DEFAULT_TEXT,
           tasks=(TEXT_TASKS,)),
    Option("name", TEXT, "the Chinese name, the first line", DEFAULT_NAME, tasks=(NAME,)),
    Option("pinyin", TEXT, "the pinyin, the second line", DEFAULT_PINYIN, tasks=(NAME,)),
    Option("student_id", TEXT, "the student ID, the third line", DEFAULT_STUDENT_ID,
           tasks=(NAME,)),
    Option("svg", TEXT, "the drawing: an SVG file's path, or the SVG itself; its stroked "
           "shapes are drawn, fills are not hatched (default: the package's house with a sun)",
           accepted="an SVG file's path or the SVG itself", tasks=(DRAWING,), document=True),
    Option("inkml", TEXT, "the recorded hand: an InkML file's path, or the InkML itself; its "
           "pen-down traces are written in their recorded order (default: the package's "
           "\"Li Ang\" sample, with times and a pen force)",
           accepted="an InkML file's path or the InkML itself", tasks=(HANDWRITING,),
           document=True),
    # On what.
    Option("surface", CHOICE, "what is written on: the desk's sheet, a sphere (a bowl, or a "
           "ball with convex), or a cylinder's label (a bottle lying on the desk, or a mug "
           "standing; axis, length), or a triangle mesh (mesh, its pose and scale, "
           "project_along) (default: the task's own, plane or sphere)",
           choices=SURFACES),
    Option("radius", NUMBER, "the sphere's or the cylinder's radius (default "
           f"{SURFACE_DEFAULTS[SPHERE]['radius_m']} m, at least {RADIUS_RANGES_M[SPHERE][0]}; "
           f"a cylinder's {SURFACE_DEFAULTS[CYLINDER]['radius_m']} m, "
           f"{RADIUS_RANGES_M[CYLINDER][0]} to {RADIUS_RANGES_M[CYLINDER][1]})", None,
           min(low for low, _ in RADIUS_RANGES_M.values()),
           max(high for _, high in RADIUS_RANGES_M.values()), unit="m", field="radius_m"),
    Option("convex", FLAG, "write on the outside (a ball, a bottle) or the inside (a bowl, a "
           "trough: --no-convex) (default: a sphere's inside, a cylinder's outside)"),
    Option("axis", CHOICE, "the cylinder's axis: lying along 'x' (across the desk) or 'y', "
           "or standing, 'z' (a mug, written on its side from the arm) "
           f"(default {SURFACE_DEFAULTS[CYLINDER]['axis']!r})", choices=("x", "y", "z")),
    Option("length", NUMBER, "the cylinder's written length along its axis: its label "
           "(default 0.2 m lying, 0.1 m standing; a mug at most 0.12 m)", None, 0.02, 0.9,
           unit="m", field="length_m"),
    Option("mesh", MESH, "the mesh written on: an STL, OBJ or PLY file (or a trimesh.Trimesh), "
           "its faces turned toward the pen; e.g. surfaces.shapes.vase() saved as an STL"),
    Option("mesh_scale", NUMBER, "the mesh file's metres per unit: 0.001 for millimetres "
           "(default 1)", None, 1e-4, 100.0, low_inclusive=False),
    Option("mesh_yaw", NUMBER, "the mesh's turn about the vertical, before it is placed "
           "(default 0)", None, -math.pi, math.pi, unit="rad", field="mesh_yaw_rad"),
    Option("position", NUMBERS, "(x, y, z), m: where a cylinder or a mesh stands: the middle "
           "of the bottom of its bounding box (default: on the desk, its top 0.1 m, under the "
           "writing area's centre, or 15 cm beyond it when written level)"),
    Option("project_along", NUMBERS, "(x, y, z): the direction the text is projected along "
           "onto a cylinder or a mesh, the way the pen approaches (default straight down, "
           "(0, 0, -1), or a mug's level (0, 1, 0); (0, 1, 0): level, away from the arm, onto "
           "a standing vase's side; across a cylinder's axis)"),
    # How.
    Option("controller", CHOICE, "'builtin': the built-in controller writes and the action "
           "offsets its joint targets; 'external': the action is the joint velocities",
           "builtin", choices=CONTROLLERS, on_command_line=False),
    Option("timing", CHOICE, "the timing policy: look-ahead ('blended'), the brief's minimum "
           "jerk, or ('recorded', the handwriting tasks) the writer's own pace, slowed until "
           "the arm keeps up", "blended", choices=tuple(plan.TIMINGS)),
    Option("pen", CHOICE, "the pen held upright, along the surface normal, or a brush along "
           "the normal (thick and thin strokes)", "vertical", choices=PEN_MODES),
    Option("font", TEXT, "the Latin font: 'hershey:NAME' or 'grid' (default hershey:futural)",
           accepted="a font name ('hershey:NAME' or 'grid')", tasks=_LETTERS),
    Option("height", NUMBER, "the cap height, or a drawing's or a hand's height (default: as "
           "large as fits, text at most 0.06 m)", None, layout.MIN_HEIGHT_M, 0.5, unit="m",
           field="height_m"),
    Option("width", NUMBER, "the drawing's or the hand's width, its height following "
           "(default: as large as fits)", None, layout.MIN_HEIGHT_M, 1.0, unit="m",
           tasks=_DOCUMENTS, field="width_m"),
    Option("wrap", FLAG, "break lines at spaces to fit the area", False, tasks=_LETTERS),
    Option("damping", NUMBER, "the IK's damped-least-squares lambda", 0.1, 0.0, 1.0),
    # Where the surface really lies.
    Option("surface_offset", NUMBERS, "(dx, dy, dz, yaw[, dr]) in m, m, m, rad[, m]: the sheet "
           "or sphere lies moved from where the plan assumes, the yaw about the writing area's "
           "centre; dr (sphere tasks only) changes the radius about the sphere's point there"),
    Option("surface_jitter", FLAG, "draw a new surface offset each episode from `random`", False),
    Option("locate", CHOICE, "'camera': find the sheet in the top_down camera's image at each "
           "episode's start and write on it where it lies", choices=("camera",), tasks=(PLANE,)),
    # Real contact.
    Option("contact", FLAG, "the sprung nib touches the surface for real and a force "
           "controller holds pen_force", False),
    Option("pen_force", NUMBER, "the pen force held with contact=True", 1.0, *_PEN_FORCE_RANGE_N,
           unit="N", field="pen_force_n"),
    # The timing policy's parameters (the timing's own defaults; `lookahead.BlendedTiming`,
    # `timing.MinJerkTiming`). The upper bounds are far beyond anything useful, and keep a
    # typo from planning for hours.
    *(Option(name, NUMBER, help_, None, 0.0, high, low_inclusive, unit, timing=True)
      for name, help_, high, low_inclusive, unit in (
          ("pen_speed", "the pen's top speed while writing", 1.0, False, "m/s"),
          ("pen_accel", "the pen's acceleration while writing", 30.0, False, "m/s^2"),
          ("travel_speed", "the pen's top speed between strokes", 1.0, False, "m/s"),
          ("travel_accel", "the pen's acceleration between strokes", 30.0, False, "m/s^2"),
          ("junction_deviation", "the cornering tolerance at sharp corners", 0.01, False, "m"),
          ("corner_tolerance", "how far a rounded corner may leave the stroke", 0.005, False,
           "m"),
          ("sharp_corner", "joins that turn more than this stay sharp corners", math.pi, False,
           "rad"),
          ("path_smoothing", "the smoothing of each stretch between stops", 0.005, False, "m"),
          ("curvature_window", "the span curvature is measured over", 0.01, False, "m"),
          ("travel_corner", "the radius of a hop's rounded corners", 0.1, True, "m"),
          ("smoothing", "each moving average on the velocity", 0.5, False, "s"),
          ("min_move", "the shortest move (minjerk)", 5.0, False, "s"))),
)
BY_NAME = {option.name: option for option in OPTIONS}


def _mesh(value):
  """A MESH option's value: a file's path as a string, or a `trimesh.Trimesh` as it is.

  The file is read, and the mesh checked, with the surface
  (`surfaces.load_mesh`): its messages name the file and the problem.
  """
  if isinstance(value, os.PathLike):
    value = os.fspath(value)
  if isinstance(value, str):
    if not value.strip():
      raise ValueError("mesh takes an STL, OBJ or PLY file's path, got an empty string")
    return value
  if type(value).__name__ == "Trimesh":  # not importing trimesh (0.9 s) to ask
    return value
  raise ValueError(f"mesh takes an STL, OBJ or PLY file's path or a trimesh.Trimesh, got "
                   f"{type(value).__name__} {value!r:.80}")


def inlined(kwargs):
  """`kwargs` with each document option given as a file's path given as the document itself,
  and a mesh's file as the `trimesh.Trimesh` read from it.

  A policy's mirror of the task is loaded with these: its sandbox sees none
  of the grader's files, and it must plan exactly what the grader planned.
  The file's bytes become the string undone by `checked.document` exactly,
  whatever their encoding (UTF-8, the bytes that are not escaped).

  Raises:
    ValueError: a document that cannot be read (`checked.document`).
  """
  result = dict(kwargs)
  for name, value in kwargs.items():
    option = BY_NAME.get(name)
    if option and option.kind == MESH and isinstance(value, (str, os.PathLike)):
      from robowriter_dmc.planning import surfaces  # trimesh, with a mesh only
      result[name] = surfaces.load_mesh(value)  # what the grader read, as it read it
      continue
    if option and option.document and isinstance(value, os.PathLike):
      value = os.fspath(value)
    if option and option.document and isinstance(value, str) and (
        not checked.is_inline_document(value)):
      result[name] = checked.document(name, value)[0].decode("utf-8", "surrogateescape")
  return result


def help_text(task_tags):
  """The options a task with `task_tags` takes, a line each, and the suite's own keywords."""
  lines = [option.describe() for option in OPTIONS if option.takes(task_tags)]
  lines.append("random (None | an int seed | a numpy RandomState), time_limit (s, default: what "
               "the plan needs and 2 s to settle), environment_kwargs (for the environment)")
  return "\n".join(lines)


def add_arguments(parser):
  """Adds a flag for each option on the command line to an argparse `parser`."""
  for option in OPTIONS:
    if not option.on_command_line:
      continue
    notes = [option.unit] if option.unit else []
    if option.default is not None and option.kind != FLAG:
      notes.append(f"default {option.default}")
    if option.tasks != _EVERY_TASK:
      notes.append(f"the {'/'.join(option.tasks)} tasks")
    help_ = option.help + (f" ({'; '.join(notes)})" if notes else "")
    if option.kind == FLAG:
      # --convex and --no-convex: a flag whose default is True somewhere (a cylinder's
      # outside) must be able to say False.
      parser.add_argument(option.flag, action=argparse.BooleanOptionalAction, default=None,
                          help=help_)
    elif option.kind == NUMBER:
      parser.add_argument(option.flag, type=float, help=help_)
    else:
      metavar = None
      if option.kind == NUMBERS:
        metavar = "DX,DY,DZ,YAW[,DR]" if option.name == "surface_offset" else "X,Y,Z"
      parser.add_argument(option.flag, metavar=metavar, help=help_)


def task_kwargs(args):
  """The task_kwargs that parsed command-line `args` (from `add_arguments`) give."""
  kwargs = {}
  for option in OPTIONS:
    value = getattr(args, option.name, None) if option.on_command_line else None
    if value is not None:
      kwargs[option.name] = option.from_text(value) if option.kind == NUMBERS else value
  return kwargs
