"""What the desk and the spherical cap share: a material that carries the written surface."""

from dm_control import composer


class SurfaceProp(composer.Entity):
  """A prop whose top face is the written surface; subclasses build its MJCF in `_build`.

  They set `_mjcf_root`, `_material_bounds` ((x_min, y_min, x_max, y_max),
  metres) and `_thickness_m` (metres under the written face).
  """

  @property
  def material_bounds(self):
    """(x_min, y_min, x_max, y_max) of the material, metres."""
    return self._material_bounds

  @property
  def thickness_m(self):
    """The material's thickness under the written face, metres."""
    return self._thickness_m

  @property
  def mjcf_model(self):
    return self._mjcf_root
