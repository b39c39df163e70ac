"""What a sprung nib touches on a surface MuJoCo cannot collide exactly: a tangent patch.

MuJoCo collides a mesh as its convex hull (a bowl filled to its rim), and a
heightfield's triangles make the nib's contact hop between them (one
contact, then two: the nib chatters; docs/contact.md has the figures). What
the nib touches instead is a small box kept tangent to the surface under it,
moved each step as a mocap body: the surface's exact point and normal where
the nib is, and one smooth contact. The sphere's cap and a mesh use it.
"""

import math

import numpy as np

from robowriter_dmc.entities import pen

# Half the side of the patch, m, and where it waits.
HALF_M = 0.01
_PARKED = np.array([0.0, 0.0, -10.0])
# How far the patch's top may drop below the surface under the nib before it is laid
# again: a tangent plane d away from its point lies d^2 kappa / 2 under a surface of
# curvature kappa (1 um: every 1.6 mm of the nib's way on a 1.3 m sphere), m.
_SAG_M = 1e-6


class ContactPatch:
  """A box, tangent to the surface under the nib, that only the nib collides with.

  Args:
    name: its MJCF body's and geom's name.
    curvature_per_m: the surface's largest curvature, 1/m: how often the
      patch is laid again as the nib moves.
  """

  def __init__(self, name, curvature_per_m):
    self._name = name
    self._relay_m2 = 2.0 * _SAG_M / max(curvature_per_m, 1e-9)  # squared distance, m^2
    self._body = None
    self._physics = self._data = self._mocap = None
    # The surface and (u, v) the patch was laid at; None: parked.
    self._laid_on = self._laid_uv = None

  def attach(self, arena):
    """Adds the patch to `arena`'s own model.

    Mocap bodies must be children of the world body, and an entity's bodies
    hang from its attachment frame: the patch goes straight under the world.
    """
    self._body = arena.mjcf_model.worldbody.add("body", name=self._name, mocap=True)
    self._body.add("geom", name=self._name, type="box", size=(HALF_M,) * 3,
                   pos=(0, 0, -HALF_M), contype=0, conaffinity=pen.NIB_CONTYPE,
                   solref=pen.CONTACT_SOLREF, solimp=pen.CONTACT_SOLIMP,
                   condim=pen.CONTACT_CONDIM, group=3, rgba=(0, 0, 0, 0))

  def park(self, physics):
    """Moves the patch out of reach (the arm starts far above the surface)."""
    physics.bind(self._body).mocap_pos = _PARKED
    self._laid_on = None

  def follow(self, physics, surface, point, uv, distance_m, on_material):
    """Puts the patch tangent to `surface` (where it lies) under `point`.

    It is laid again once the nib has gone so far that its top would lie more
    than `_SAG_M` under the surface. Away from the material (`on_material`
    False) or far above or below the surface, it is parked out of reach:
    there is nothing to touch there.

    Args:
      physics: the environment's physics.
      surface: the surface where it lies.
      point: (3,) the nib, m.
      uv: (u, v), m: the nib's layout point on `surface`'s projection.
      distance_m: `surface.signed_distance(point)`, m.
      on_material: whether `point` is over the material.
    """
    if self._physics is not physics:  # it runs every step: bind once
      self._physics = physics
      self._data = physics.data.ptr
      self._mocap = int(physics.bind(self._body).mocapid)
    data, mocap = self._data, self._mocap
    if not on_material or not -HALF_M < distance_m < HALF_M:
      if self._laid_on is not None:
        data.mocap_pos[mocap] = _PARKED
        self._laid_on = None
      return
    u, v = uv
    if surface is self._laid_on:
      lu, lv = self._laid_uv
      if (u - lu)**2 + (v - lv)**2 < self._relay_m2:
        return
    self._laid_on, self._laid_uv = surface, (u, v)
    top = surface.project_point(u, v)
    data.mocap_pos[mocap] = top
    data.mocap_quat[mocap] = _quat_from_z(*surface.normal_at(top).tolist())


def _quat_from_z(x, y, z):
  """(w, x, y, z) of the shortest rotation taking +z to the unit vector (x, y, z)."""
  w = 1.0 + z
  norm = math.sqrt(w * w + x * x + y * y)
  return (w / norm, -y / norm, x / norm, 0.0)
