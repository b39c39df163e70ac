"""What would break a real arm: the pen driven through the surface, the arm into anything solid.

The scene has no contacts (the controller holds the pen on the surface), so
nothing in the physics stops a policy from pushing the arm through the desk.
`FaultWatch` looks for it instead, and the task ends the episode on the first
`Fault`:

- the pen tip deeper than `PEN_DEPTH_LIMIT_M` into the material (the desk's
  paper or the spherical cap), from the tip's signed distance, every step;
- a link or the pen's barrel into a solid thing of the cell (the desk, its
  top and edges; the sphere's bowl or ball, rim included; the floor; the
  arm's mount) or into another link: MuJoCo's collision detection, every few
  steps, on a copy of the model in which the arm's and pen's geoms collide
  with each other and with those solids (which collide with nothing in the
  real physics). Pairs that touch by design are excepted: those that touch
  at the start and rest poses (the shoulder on the base), and the solids
  against the geoms that at most one joint moves (the base, its foot in its
  mount; the shoulder's housings, turned by the pan alone: whatever solid
  lies in their sweep, such as the bowl's near rim, lies there as the cell
  is built);
- the physics diverging: MuJoCo then warns of bad values and resets the
  state, time included; the clock going back is checked every step, and
  the warnings say which values were bad.
"""

import dataclasses

import mujoco
import numpy as np

PEN_DEPTH_LIMIT_M = 0.005
# Geoms may overlap by this much before it counts.
_TOLERANCE_M = 0.001
# Steps between the geometric checks (the tip's depth is checked every step).
_CHECK_EVERY = 10
# The bits of MuJoCo's int32 contact masks.
_MASK_BITS = 31
_DIVERGENCE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                        mujoco.mjtWarning.mjWARN_BADQPOS)
FAULT_KINDS = ("pen_through_surface", "arm_hit_surface", "self_collision", "physics_diverged")
# A policy in a process of its own (the grader's boundary) ends the episode with one of these:
# it raised, gave no answer in time, answered with something not an action, or its process died.
POLICY_FAULT_KINDS = ("policy_error", "policy_timeout", "bad_action", "policy_exited")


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
    solids: {what, in words ("the floor"): [its MJCF geoms]} of the solid
      things the arm must not run into.
    material_bounds: (x_min, y_min, x_max, y_max) of the material that has
      the surface (the desk top, the cap), metres.
    rest_poses: joint poses at which touching geoms are touching by design.
    qpos_index: the arm's joints in qpos.
  """

  def __init__(self, physics, arm_geoms, solids, material_bounds, rest_poses, qpos_index):
    self._model = physics.model.ptr
    self._to_material = None
    self._bounds = material_bounds
    self._qpos_index = qpos_index
    arm_ids = [int(i) for i in physics.bind(arm_geoms).element_id]
    # Each solid's geoms share one mask bit (and name), each arm geom has its own.
    self._solid_names = list(solids)
    solid_ids = [[int(i) for i in physics.bind(geoms).element_id] for geoms in solids.values()]
    self._solid_of = {g: k for k, ids in enumerate(solid_ids) for g in ids}
    self._collision_model = self._model.__copy__()
    self._collision_data = mujoco.MjData(self._collision_model)
    n_arm, everything = len(arm_ids), np.arange(len(arm_ids) + len(solid_ids))
    # First every arm geom with every arm geom and solid (solids not with each other) ...
    self._collide(arm_ids, solid_ids, np.ones_like(everything), np.ones(n_arm, int))
    self._touching_by_design = set()  # of `_pair` keys
    for pose in rest_poses:
      self._touching_by_design |= {self._pair(*geoms) for geoms, _ in self._contacts(pose, -np.inf)}
    # A geom that at most one joint moves stays or turns in place (the base; the shoulder's, by
    # the pan): a solid in its sweep lies there as the cell is built, whatever the arm does.
    for geom in arm_ids:
      if _joints_above(self._model, self._model.geom_bodyid[geom]) <= 1:
        self._touching_by_design |= {(-1 - k, geom) for k in range(len(solid_ids))}
    # ... and, with a bit for each, not the pairs that touch by design: then a
    # check mostly finds no contact at all, at a quarter of the cost.
    if len(everything) <= _MASK_BITS:
      bit_of = {g: k for k, g in enumerate(arm_ids)}
      bit_of.update({-1 - k: n_arm + k for k in range(len(solid_ids))})
      bits = 1 << everything
      affinity = np.full(n_arm, int(bits.sum()))
      for a, b in self._touching_by_design:  # b is an arm geom, a a solid's key or an arm geom
        affinity[bit_of[b]] &= ~bits[bit_of[a]]
        if a >= 0:
          affinity[bit_of[a]] &= ~bits[bit_of[b]]
      self._collide(arm_ids, solid_ids, bits, affinity)
    self.reset()

  def prop_moved(self, to_material_frame=None):
    """The prop with the surface has been placed anew: the collision copy takes its pose and shape.

    Args:
      to_material_frame: function (N, 3) world points -> the same points in
        the frame the material bounds were given in; None for the world's.
    """
    self._to_material = to_material_frame
    model, copy = self._model, self._collision_model
    for field in ("body_pos", "body_quat", "mesh_vert", "geom_aabb", "geom_rbound"):
      getattr(copy, field)[:] = getattr(model, field)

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
    return self._collision(data, time_s)

  def _over_material(self, points):
    if self._to_material is not None:
      points = self._to_material(points)
    x_min, y_min, x_max, y_max = self._bounds
    return ((points[:, 0] >= x_min) & (points[:, 0] <= x_max) &
            (points[:, 1] >= y_min) & (points[:, 1] <= y_max))

  def _collide(self, arm_ids, solid_ids, contype, arm_affinity):
    """Sets the collision copy's masks: the arm's geoms', then each solid's geoms' (which seek
    nothing themselves), to these bits; the rest's to none."""
    model = self._collision_model
    model.geom_contype[:] = model.geom_conaffinity[:] = 0
    model.geom_contype[arm_ids] = contype[:len(arm_ids)]
    model.geom_conaffinity[arm_ids] = arm_affinity
    for ids, kind in zip(solid_ids, contype[len(arm_ids):]):
      model.geom_contype[ids] = kind
    # The broad phase filters bodies by these, which the compiler derived from the geoms'.
    model.body_contype[:] = model.body_conaffinity[:] = 0
    for geom in np.flatnonzero(model.geom_contype):
      body = model.geom_bodyid[geom]
      model.body_contype[body] |= model.geom_contype[geom]
      model.body_conaffinity[body] |= model.geom_conaffinity[geom]

  def _pair(self, a, b):
    """The key of a touching pair of geoms: sorted, a solid's geom as the solid (-1 - its index)."""
    a, b = (-1 - self._solid_of[g] if g in self._solid_of else g for g in (a, b))
    return (a, b) if a < b else (b, a)

  def _collision(self, data, time_s):
    """A Fault for the deepest contact not by design: into a solid first, else between links."""
    hits = []  # (into a solid, depth in m, the pair's key, the geoms)
    for geoms, depth_m in self._contacts(data.qpos[self._qpos_index], _TOLERANCE_M):
      key = self._pair(*geoms)
      if key not in self._touching_by_design:
        hits.append((key[0] < 0, depth_m, key, geoms))
    if not hits:
      return None
    into_solid, depth_m, (a, b), geoms = max(hits)
    if into_solid:
      return Fault("arm_hit_surface", time_s, f"{self._collision_model.geom(b).name} hit "
                   f"{self._solid_names[-1 - a]} ({1e3 * depth_m:.1f} mm in)")
    names = [self._collision_model.geom(g).name for g in geoms]
    return Fault("self_collision", time_s, f"{names[0]} hit {names[1]}")

  def _contacts(self, joint_pos, tolerance_m):
    """[((geom, geom) sorted ids, depth in m)] of the geoms overlapping by more than
    `tolerance_m` at `joint_pos`."""
    data = self._collision_data
    data.qpos[self._qpos_index] = joint_pos
    mujoco.mj_kinematics(self._collision_model, data)
    mujoco.mj_collision(self._collision_model, data)
    if not data.ncon:
      return []
    contacts = data.contact
    overlapping = contacts.dist < -tolerance_m
    pairs = np.sort(contacts.geom[overlapping], axis=1).tolist()
    return [(tuple(pair), -dist) for pair, dist in zip(pairs, contacts.dist[overlapping].tolist())]


def _joints_above(model, body):
  """How many joints lie between `body` and the world (its own included)."""
  count = 0
  while body:
    count += int(model.body_jntnum[body])
    body = model.body_parentid[body]
  return count
