"""A task's keyword arguments checked into its `TaskSettings`, by the table `options.OPTIONS`.

Each option is checked alone by its row (`options.Option.check`); here are
the checks of a task's options together: which the task takes, which the
surface takes, and which contradict each other. A `ValueError` names what
was wrong and what is accepted, before anything is built.
"""

import dataclasses
import math
from typing import Optional

from robowriter_dmc import checked
from robowriter_dmc import options
from robowriter_dmc.planning import offset as offset_lib


@dataclasses.dataclass(frozen=True)
class TaskSettings:
  """One task's options, each checked: what `check` makes of its keyword arguments.

  An option the task does not take is None (the plane's `radius_m`).
  The defaults are `OPTIONS`'s; see there, and `help_text`, for each.

  Attributes:
    text: what is written; for the *_name tasks, their three lines.
    name, pinyin, student_id: the *_name tasks' lines.
    svg: the *_drawing tasks' SVG: a file's path, or the SVG itself.
    inkml: the *_handwriting tasks' InkML: a file's path, or the InkML
      itself.
    surface: what is written on, one of `SURFACES` (the task's own if not
      given).
    radius_m, convex: the sphere's or the cylinder's (their defaults filled
      in); None on the plane.
    axis, length_m: the cylinder's; None on another surface.
    position, project_along: where a cylinder or a mesh stands and the
      direction its text is projected along, (x, y, z) tuples, or None for
      its defaults.
    mesh, mesh_scale, mesh_yaw_rad: the mesh's (a path or a
      `trimesh.Trimesh`); None on another surface.
    controller, timing, pen, font, height_m, width_m, wrap, damping: how it
      is written.
    timing_params: the timing policy's parameters that were given, by
      short name (`plan.make_timing`).
    surface_offset: an `offset.SurfaceOffset`, or None.
    surface_jitter, locate: where the surface lies.
    contact, pen_force_n: real contact and the force it holds.
  """
  text: Optional[str]
  name: Optional[str]
  pinyin: Optional[str]
  student_id: Optional[str]
  svg: Optional[str]
  inkml: Optional[str]
  surface: str
  radius_m: Optional[float]
  convex: Optional[bool]
  axis: Optional[str]
  length_m: Optional[float]
  position: Optional[tuple]
  mesh: object
  mesh_scale: Optional[float]
  mesh_yaw_rad: Optional[float]
  project_along: Optional[tuple]
  controller: str
  timing: str
  pen: str
  font: Optional[str]
  height_m: Optional[float]
  width_m: Optional[float]
  wrap: Optional[bool]
  damping: float
  surface_offset: Optional[offset_lib.SurfaceOffset]
  surface_jitter: bool
  locate: Optional[str]
  contact: bool
  pen_force_n: Optional[float]
  timing_params: dict


def check(task_name, task_tags, kwargs):
  """The task's `TaskSettings` from its keyword arguments (its options only), each checked.

  Args:
    task_name: the task's name, for the messages.
    task_tags: its families' tags ("plane" or "sphere"; "name", "text",
      "drawing" or "handwriting").
    kwargs: the options given, by name (not `SUITE_KEYWORDS`).

  Raises:
    ValueError: an option the task does not take, a value it does not
      accept, or options that contradict each other.
  """
  taken = [o for o in options.OPTIONS if o.takes(task_tags)]
  unknown = sorted(set(kwargs) - {o.name for o in taken})
  if unknown:
    elsewhere = [f"{name} ({'/'.join(options.BY_NAME[name].tasks)} tasks)" for name in unknown
                 if name in options.BY_NAME]
    raise ValueError(
        f"unknown task_kwargs {unknown} for {task_name}"
        + (f"; only other tasks take {', '.join(elsewhere)}" if elsewhere else "")
        + f"; {task_name} takes {[o.name for o in taken if not o.timing]}, the timing "
        f"parameters {[o.name for o in taken if o.timing]}, and "
        f"{', '.join(options.SUITE_KEYWORDS)}")
  # None is a value like any other, except for the options whose default it is.
  given = {o.name: o.check(kwargs[o.name]) for o in taken
           if o.name in kwargs and not (kwargs[o.name] is None and o.default is None)}
  surface = given.get("surface", options.SPHERE if options.SPHERE in task_tags else options.PLANE)
  given["surface"] = surface
  _check_surface(given, surface)
  if "surface_offset" in given:
    given["surface_offset"] = _surface_offset(given["surface_offset"], surface == options.SPHERE)
  if given.get("timing") == "recorded" and options.HANDWRITING not in task_tags:
    raise ValueError(f"timing='recorded' replays a recorded hand's pace: only the handwriting "
                     f"tasks take it; {task_name} takes timing "
                     f"{[t for t in options.BY_NAME['timing'].choices if t != 'recorded']}")
  _check_together(given)
  fields = {o.field or o.name: None for o in options.OPTIONS if not o.timing}
  fields.update({o.field or o.name: given.get(o.name, o.default) for o in taken if not o.timing})
  for field, default in options.SURFACE_DEFAULTS.get(surface, {}).items():
    if fields[field] is None:
      fields[field] = default
  fields["timing_params"] = {o.name: given[o.name] for o in taken if o.timing and o.name in given}
  return TaskSettings(**fields)


def _check_surface(given, surface):
  """An option of another surface than `surface`, or a radius out of its range: a ValueError."""
  for option in options.OPTIONS:
    owners = [kind for kind, defaults in options.SURFACE_DEFAULTS.items()
              if (option.field or option.name) in defaults]
    if option.name in given and owners and surface not in owners:
      raise ValueError(f"{option.name} is an option of the {' and the '.join(owners)} surface, "
                       f"and the surface is {surface!r}: pass surface={owners[-1]!r} with it")
  if "radius" in given:
    low, high = options.RADIUS_RANGES_M[surface]
    checked.real(f"a {surface}'s radius", given["radius"], low, high, unit="m")
  if "position" in given:
    given["position"] = _three_numbers("position", given["position"])
  if "project_along" in given:
    given["project_along"] = _three_numbers("project_along", given["project_along"])
    _check_project_along(given["project_along"])
  if surface == options.MESH_SURFACE:
    if "mesh" not in given:
      raise ValueError("surface='mesh' takes mesh=, an STL, OBJ or PLY file's path (or a "
                       "trimesh.Trimesh); e.g. robowriter_dmc.planning.surfaces.shapes.vase()")
  if given.get("locate") and surface != options.PLANE:
    raise ValueError(f"locate='camera' finds the desk's sheet: it takes surface='plane', "
                     f"not {surface!r}")


def _three_numbers(name, value):
  """`value` as a tuple of three finite floats, or a ValueError naming `name`."""
  if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 3:
    raise ValueError(f"{name} takes three numbers (x, y, z), got {value!r}")
  return tuple(checked.real(f"{name}'s {axis}", v, -10.0, 10.0) for axis, v in zip("xyz", value))


def _check_project_along(direction):
  """A ValueError unless `direction` points the pen down or level (not up, not nowhere)."""
  length = math.sqrt(sum(c * c for c in direction))
  if not length > 1e-9:
    raise ValueError(f"project_along must be a non-zero direction (x, y, z), got {direction}")
  if direction[2] / length > math.sin(math.radians(5.0)):
    raise ValueError(f"project_along={direction} points up: the pen writes downward or level "
                     f"(z <= 0), e.g. (0, 0, -1) from above or (0, 1, 0) away from the arm")


def _check_together(given):
  """The options that contradict each other: a ValueError that says which."""
  if "height" in given and "width" in given:
    raise ValueError("pass height or width, not both: a drawing's other side follows from its "
                     "proportions")
  if given.get("surface_offset") and given.get("surface_jitter"):
    raise ValueError("surface_offset and surface_jitter=True both say where the surface lies; "
                     "pass one of them")
  if "pen_force" in given and not given.get("contact"):
    raise ValueError("pen_force is the force held in contact; pass contact=True with it")
  if given.get("pen") == "brush" and given.get("contact"):
    raise ValueError("pen='brush' is a kinematic brush: it takes contact=False")


def _surface_offset(value, sphere):
  """`surface_offset` as an `offset.SurfaceOffset`, each component checked.

  Args:
    value: (dx, dy, dz, yaw) in m, m, m, rad, or on a sphere
      (dx, dy, dz, yaw, dr) with dr the radius change, m.
    sphere: whether the surface is a sphere: only a sphere takes dr.
  """
  if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) not in (4, 5):
    raise ValueError(f"surface_offset takes 4 numbers (dx, dy, dz, yaw) in m, m, m, rad, or on "
                     f"the sphere tasks 5 (dx, dy, dz, yaw, dr), dr the radius change in m, "
                     f"got {value!r}")
  if len(value) == 5 and not sphere:
    raise ValueError(f"surface_offset's 5th number, dr, changes a sphere's radius and a plane "
                     f"has none: the plane tasks take 4 numbers (dx, dy, dz, yaw) in m, m, m, "
                     f"rad, got {value!r}")
  return offset_lib.SurfaceOffset(*(
      checked.real(f"surface_offset's {name}", v, -bound, bound, unit=unit)
      for name, v, (bound, unit) in zip(("dx", "dy", "dz", "yaw", "dr"), value,
                                        offset_lib.OFFSET_BOUNDS)))
