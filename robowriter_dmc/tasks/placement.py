"""Where the written surface lies this episode, and what that means for the ink.

The plan is made for the surface where the task is told it is. The surface
in the scene may lie moved (`offset.SurfaceOffset`): fixed by the task's
`surface_offset`, or drawn anew each episode with `surface_jitter`. Ink and
faults are then judged against the surface where it lies, and the sheet's
bounds in its own frame.
"""

import math

from robowriter_dmc.planning import offset as offset_lib
from robowriter_dmc.planning.surfaces import projection as projection_lib


class SurfacePlacement:
  """The surface's offset this episode, and the moved surface and sheet it gives.

  Args:
    surface: the planned `Surface`.
    pivot_xy: (x, y) the yaw turns about (the writing area's centre), m.
    sheet_bounds: (x_min, y_min, x_max, y_max) of the material that takes
      ink, in its own frame, m.
    offset: the fixed `offset.SurfaceOffset`; None for none.
    jitter_bounds: None, or draw an offset each episode within these bounds
      (dx, dy, dz, yaw, dr), m and rad: the surface kind's (`offset.PLANE_JITTER`,
      `offset.SPHERE_JITTER`).
  """

  def __init__(self, surface, pivot_xy, sheet_bounds, offset=None, jitter_bounds=None):
    self._planned = surface
    self._pivot = pivot_xy
    self.sheet_bounds = sheet_bounds
    self._fixed = offset or offset_lib.SurfaceOffset()
    self._fixed.moved(surface, pivot_xy)  # a radius change on a plane: refused now, not at reset
    self.jitter_bounds = jitter_bounds
    self.surface = surface
    along = projection_lib.of(surface)
    self._across = None if along.is_down and along.origin == (0.0, 0.0, 0.0) else along
    self._set_offset(self._fixed)

  def new_episode(self, physics, prop, watch, random_state):
    """Places `prop` (and tells the fault `watch`) for a new episode."""
    if self.jitter_bounds is not None:
      self._set_offset(offset_lib.SurfaceOffset.draw(random_state, self.jitter_bounds))
    prop.place(physics, self.offset, self._pivot)
    self.surface = self.offset.moved(self._planned, self._pivot)
    watch.prop_moved(self.to_sheet_frame if self.offset.yaw_rad else None)

  def to_sheet_frame(self, points):
    """World points in the surface's own frame: where they are on the material."""
    return self.offset.undo(points, self._pivot)

  def carried(self, points):
    """Planned points carried with the surface: where they lie on it now.

    With a radius change the rigid motion is not enough (the re-curved sphere
    is up to 2 mm off it at the writing area's corners, for the 0.5 mm of the
    report's coverage): each point also keeps its height above the surface
    (`offset.SurfaceOffset.carry`).
    """
    return self.offset.carry(points, self._planned, self._pivot)

  def on_sheet(self, tip):
    """Whether a (3,) tip is over the material, which takes ink.

    `to_sheet_frame`'s x and y, in plain floats: it runs every step. Across
    a surface written along another direction (a standing mug), the tip's
    (u, v) on its layout plane.
    """
    if self._across is not None:
      u, v = self._across.to_layout(self.to_sheet_frame(tip[None]))[0, :2].tolist()
      x_min, y_min, x_max, y_max = self.sheet_bounds
      return x_min <= u <= x_max and y_min <= v <= y_max
    x, y = float(tip[0]), float(tip[1])
    if self._undo_xy is not None:
      px, py, dx, dy, cos, sin = self._undo_xy
      u, v = x - px - dx, y - py - dy
      x, y = u * cos + v * sin + px, v * cos - u * sin + py
    x_min, y_min, x_max, y_max = self.sheet_bounds
    return x_min <= x <= x_max and y_min <= y <= y_max

  def _set_offset(self, offset):
    self.offset = offset
    moved = offset.dx_m or offset.dy_m or offset.yaw_rad  # in x and y (a height or radius is not)
    self._undo_xy = (self._pivot[0], self._pivot[1], offset.dx_m, offset.dy_m,
                     math.cos(offset.yaw_rad), math.sin(offset.yaw_rad)) if moved else None
