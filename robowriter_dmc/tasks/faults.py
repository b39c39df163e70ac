"""What would break a real arm: the pen driven through the surface, the arm into it or into itself.

The scene has no contacts (the controller holds the pen on the surface), so
nothing in the physics stops a policy from pushing the arm through the desk.
`FaultWatch` looks for it instead, and the task ends the episode on the first
`Fault`:

- the pen tip deeper than `PEN_DEPTH_LIMIT_M` into the material (the desk's
  paper or the spherical cap), from the tip's signed distance, every step;
- a link or the pen's barrel into the material: each capsule or cylinder
  of the arm and pen is checked as its axis' end and middle points with its
  radius, against the surface's signed distance, every few steps. Within
  `_BASE_CLEARANCE_M` of the base axis the shoulder sweeps over the near
  edge of the sheet (and under a bowl's rising rim) by construction, so the
  material counts only beyond it;
- the arm into itself: MuJoCo's collision detection on a copy of the model
  in which the arm's and pen's geoms collide (links that touch by
  construction, at the start and rest poses, excepted), every few steps;
- the physics diverging: MuJoCo then warns of bad values and resets the
  state, time included; the clock going back is checked every step, and
  the warnings say which values were bad.
"""

import dataclasses

import mujoco
import numpy as np

PEN_DEPTH_LIMIT_M = 0.005
# Links may graze the material by this much before it counts.
_BODY_TOLERANCE_M = 0.001
_SELF_TOLERANCE_M = 0.001
_BASE_CLEARANCE_M = 0.25
# Steps between the geometric checks (the tip's depth is checked every step).
_CHECK_EVERY = 10
# The bits of MuJoCo's int32 contact masks.
_MASK_BITS = 31
_DIVERGENCE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                        mujoco.mjtWarning.mjWARN_BADQPOS)
FAULT_KINDS = ("pen_through_surface", "arm_hit_surface", "self_collision", "physics_diverged")


@dataclasses.dataclass(frozen=True)
class Fault:
  """Why an episode was ended early.

  Attributes:
    kind: one of `FAULT_KINDS`.
    time_s: simulated time at which it was found, seconds.
    detail: what happened, in words.
  """
  kind: str
  time_s: float
  detail: str

  def __str__(self):
    return f"{self.kind} at t = {self.time_s:.3f} s: {self.detail}"


class FaultWatch:
  """Checks one physics for faults, step by step.

  Args:
    physics: the environment's physics.
    arm_geoms: the MJCF geoms of the arm and the pen's body (not its nib).
    surface: the task's `Surface`.
    material_bounds: (x_min, y_min, x_max, y_max) of the material that has
      the surface (the desk top, the cap), metres.
    thickness_m: the material's thickness under the surface, metres.
    rest_poses: joint poses at which touching links are touching by design.
    qpos_index: the arm's joints in qpos.
  """

  def __init__(self, physics, arm_geoms, surface, material_bounds, thickness_m, rest_poses,
               qpos_index):
    model = physics.model.ptr
    self._surface = surface
    self._to_material = None
    self._bounds = material_bounds
    self._thickness_m = thickness_m
    self._geom_ids = np.asarray(physics.bind(arm_geoms).element_id)
    self._names = [physics.model.id2name(int(i), "geom") for i in self._geom_ids]
    # Each geom's radius, at its two ends and its centre (the points checked).
    self._radius = np.tile(model.geom_size[self._geom_ids, 0], 3)
    self._half_length = np.where(
        np.isin(model.geom_type[self._geom_ids],
                (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER)),
        model.geom_size[self._geom_ids, 1], 0.0)
    self._reach = model.geom_size[self._geom_ids, 0] + self._half_length  # centre to farthest point
    self._qpos_index = qpos_index
    # A copy of the model in which only the arm's and pen's geoms collide ...
    self._collision_model = model.__copy__()
    self._collision_data = mujoco.MjData(self._collision_model)
    self._collide(np.ones(len(self._geom_ids), int), np.ones(len(self._geom_ids), int))
    self._touching_by_design = set()
    for pose in rest_poses:
      self._touching_by_design |= set(self._contacts(pose, tolerance_m=-np.inf))
    # ... and, with a bit per geom, not the pairs that touch by design: then a
    # check mostly finds no contact at all, at a quarter of the cost.
    if len(self._geom_ids) <= _MASK_BITS:
      index = {int(g): k for k, g in enumerate(self._geom_ids)}
      bits = 1 << np.arange(len(self._geom_ids))
      affinity = np.full(len(self._geom_ids), int(bits.sum()))
      for pair in self._touching_by_design:
        a, b = index[pair[0]], index[pair[1]]
        affinity[a] &= ~bits[b]
        affinity[b] &= ~bits[a]
      self._collide(bits, affinity)
    self.reset()

  def move_surface(self, surface, to_material_frame=None):
    """The surface has moved: `surface` is where it is now.

    Args:
      surface: the moved `Surface`.
      to_material_frame: function (N, 3) world points -> the same points in
        the frame the material bounds were given in; None for the world's.
    """
    self._surface, self._to_material = surface, to_material_frame

  def reset(self):
    self._steps = 0
    self._last_time_s = -np.inf

  def check(self, data, tip_distance_m, tip_pos):
    """The first `Fault` found in this step's state, or None.

    Args:
      data: the physics' `MjData`, after the step.
      tip_distance_m: the pen tip's signed distance to the surface, m.
      tip_pos: (3,) the pen tip, m.
    """
    time_s = data.time
    if time_s < self._last_time_s:  # a reset inside the step: MuJoCo found bad values
      bad = [mujoco.mjtWarning(k).name[10:].lower() for k in _DIVERGENCE_WARNINGS
             if data.warning[k].number]
      return Fault("physics_diverged", self._last_time_s,
                   f"MuJoCo found bad {' and '.join(bad) or 'state'} values and reset the state "
                   "(the simulation became unstable)")
    self._last_time_s = time_s
    if tip_distance_m < -PEN_DEPTH_LIMIT_M and self._over_material(tip_pos[None])[0]:
      return Fault("pen_through_surface", time_s,
                   f"the pen tip went {-1e3 * tip_distance_m:.1f} mm into the surface "
                   f"(at most {1e3 * PEN_DEPTH_LIMIT_M:.0f} mm)")
    self._steps += 1
    if self._steps % _CHECK_EVERY:
      return None
    return self._body_fault(data, time_s) or self._self_collision(data, time_s)

  def _over_material(self, points, clearance_m=0.0):
    if self._to_material is not None:
      points = self._to_material(points)
    x_min, y_min, x_max, y_max = self._bounds
    return ((points[:, 0] >= x_min) & (points[:, 0] <= x_max) &
            (points[:, 1] >= y_min) & (points[:, 1] <= y_max) &
            (np.hypot(points[:, 0], points[:, 1]) > clearance_m))

  def _body_fault(self, data, time_s):
    centre = data.geom_xpos[self._geom_ids]
    # Mostly the arm is clear: no point of a geom is nearer the surface than its
    # centre less its reach (a signed distance changes at most 1 m per m).
    if (self._reach - self._surface.signed_distance(centre)).max() <= _BODY_TOLERANCE_M:
      return None
    axis = data.geom_xmat[self._geom_ids][:, 2::3]  # the geom frame's z axis (a column)
    offsets = self._half_length[:, None] * axis
    points = np.concatenate([centre - offsets, centre, centre + offsets])
    radius = self._radius
    depth = radius - self._surface.signed_distance(points)  # > 0: inside the material
    inside = ((depth > _BODY_TOLERANCE_M) & (depth < self._thickness_m + 2 * radius) &
              self._over_material(points, _BASE_CLEARANCE_M))
    if not inside.any():
      return None
    worst = int(np.argmax(np.where(inside, depth, -np.inf)))
    return Fault("arm_hit_surface", time_s,
                 f"{self._names[worst % len(self._names)]} went {1e3 * depth[worst]:.1f} mm "
                 "into the surface")

  def _collide(self, contype, conaffinity):
    """Sets the collision copy's geom masks: the watched geoms' to these, the rest's to none."""
    model = self._collision_model
    model.geom_contype[:] = model.geom_conaffinity[:] = 0
    model.geom_contype[self._geom_ids], model.geom_conaffinity[self._geom_ids] = contype, conaffinity
    # The broad phase filters bodies by these, which the compiler derived from the geoms'.
    model.body_contype[:] = model.body_conaffinity[:] = 0
    for geom, kind, affinity in zip(self._geom_ids, contype, conaffinity):
      body = model.geom_bodyid[geom]
      model.body_contype[body] |= kind
      model.body_conaffinity[body] |= affinity

  def _self_collision(self, data, time_s):
    hits = [pair for pair in self._contacts(data.qpos[self._qpos_index], _SELF_TOLERANCE_M)
            if pair not in self._touching_by_design]
    if not hits:
      return None
    names = [self._collision_model.geom(i).name for i in hits[0]]
    return Fault("self_collision", time_s, f"{names[0]} hit {names[1]}")

  def _contacts(self, joint_pos, tolerance_m):
    """Sorted geom-id pairs that overlap by more than `tolerance_m` at `joint_pos`."""
    data = self._collision_data
    data.qpos[self._qpos_index] = joint_pos
    mujoco.mj_kinematics(self._collision_model, data)
    mujoco.mj_collision(self._collision_model, data)
    if not data.ncon:
      return []
    contacts = data.contact
    overlapping = contacts.geom[contacts.dist < -tolerance_m]
    return [tuple(pair) for pair in np.sort(overlapping, axis=1).tolist()]
