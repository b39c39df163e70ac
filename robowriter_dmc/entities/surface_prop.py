"""What the desk and the spherical cap share: a material that carries the written surface."""

from dm_control import composer
from dm_control import mjcf
import numpy as np

from robowriter_dmc.entities import assets
from robowriter_dmc.planning import layout as layout_lib

_USABLE = layout_lib.WritingArea().usable()
# Where a prop written from above must lie, in words: the desk's writing area, in the arm's reach.
REACH_WORDS = (f"the desk's writing area, in the arm's reach (x {_USABLE[0]:g} to "
               f"{_USABLE[2]:g} m, y {_USABLE[1]:g} to {_USABLE[3]:g} m, seen from above): move "
               f"it there (position)")


class SurfaceProp(composer.Entity):
  """A prop whose top face is the written surface; subclasses build its MJCF in `_build`.

  They set `_mjcf_root`, `_material_bounds` ((x_min, y_min, x_max, y_max),
  metres), `_sheet_bounds` (the same, of what takes ink), `_body` (the body
  that carries the surface: moving it moves the
  surface), and `_solids` ({what, in words: [the MJCF geoms that are its
  solid material]}); with a contact patch, `_patch`.
  """

  # A `contact_patch.ContactPatch` a sprung nib touches, kept tangent under it (the sphere's
  # and a mesh's, with contact); None where the nib touches the prop itself.
  _patch = None

  def _load_labelled(self, model, name, surface, label_bounds):
    """Starts a prop that carries `surface` with a label: reads `xml/MODEL.xml` as its model,
    named `name`, whose body `model` carries the surface; the label, (x_min, y_min, x_max,
    y_max) or (u_min, v_min, u_max, v_max) `label_bounds`, m, is the material and takes ink."""
    self._mjcf_root = mjcf.from_path(assets.xml_path(f"{model}.xml"))
    self._mjcf_root.model = name
    self._surface = surface
    self._material_bounds = self._sheet_bounds = tuple(label_bounds)
    self._body = self._mjcf_root.find("body", model)

  def attach_to(self, arena):
    """Attaches the prop to `arena`, and its contact patch, if any (straight under the world)."""
    arena.attach(self)
    if self._patch is not None:
      self._patch.attach(arena)

  def initialize_episode(self, physics, random_state):
    """Parks the contact patch, if any: the arm starts far from the surface."""
    del random_state
    if self._patch is not None:
      self._patch.park(physics)

  def follow(self, physics, surface, point, distance_m, on_cap):
    """Keeps the contact patch, if any, tangent to `surface` under `point`.

    Args:
      physics: the environment's physics.
      surface: the `Surface` where it really lies.
      point: (3,) the nib, m.
      distance_m: `surface.signed_distance(point)`, m.
      on_cap: whether `point` is over the material.
    """
    if self._patch is None:
      return
    projection = getattr(surface, "projection", None)  # none: straight down, (u, v) = (x, y)
    uv = point[:2] if projection is None else projection.to_layout(point[None])[0, :2]
    self._patch.follow(physics, surface, point, (float(uv[0]), float(uv[1])), distance_m,
                       on_cap)

  @property
  def follows(self):
    """Whether `follow` has anything to do: only a contact patch moves."""
    return self._patch is not None

  @property
  def body(self):
    """The MJCF body that carries the written surface."""
    return self._body

  def place(self, physics, offset, pivot_xy):
    """Moves the surface by `offset` (an `offset.SurfaceOffset`) from where it was built.

    The body moves rigidly: the yaw about `pivot_xy` ((x, y), m), then the
    shift. The sphere's radius change re-curves its mesh (`SphereCap.place`).
    """
    built_at = np.zeros(3) if self._body.pos is None else np.asarray(self._body.pos, float)
    bound = physics.bind(self._body)
    bound.pos, bound.quat = offset.apply(built_at, pivot_xy), offset.quat

  @property
  def material_bounds(self):
    """(x_min, y_min, x_max, y_max) of the material, metres."""
    return self._material_bounds

  @property
  def sheet_bounds(self):
    """(x_min, y_min, x_max, y_max) of what takes ink (the paper, the cap), metres, in its frame."""
    return self._sheet_bounds

  @property
  def solids(self):
    """{what, in words: [its MJCF geoms]}: the material the arm must not run into."""
    return self._solids

  @property
  def mjcf_model(self):
    return self._mjcf_root
