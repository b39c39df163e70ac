"""The writing task: a UR5e writes text with a pen on a surface.

One task class serves the plane and the sphere: they differ only in the
`Surface` and in the prop that shows it (a desk, or a spherical cap).

Each control step, `before_step` samples the plan at the end of the step and
runs one differential-IK step toward it; the result goes to the position
servos with the target velocity fed forward. `after_step` records where the
simulated tip really was; the ink comes from that record.
"""

import dataclasses

from dm_control import composer
from dm_control import mjcf
from dm_control.composer.observation import observable
from dm_control.utils import rewards
import mujoco
import numpy as np
from dm_env import specs

from robowriter_dmc import ik as ik_lib
from robowriter_dmc import layout as layout_lib
from robowriter_dmc import lookahead
from robowriter_dmc import plan as plan_lib
from robowriter_dmc import surfaces
from robowriter_dmc.entities import arena as arena_lib
from robowriter_dmc.entities import pen as pen_lib
from robowriter_dmc.entities import sphere_cap
from robowriter_dmc.entities import table
from robowriter_dmc.entities import ur5e
from robowriter_dmc.tasks import ink as ink_lib
from robowriter_dmc.tasks import pen_kinematics

CONTROL_TIMESTEP_S = 0.002  # the UR controller's 500 Hz
PEN_MODES = ("vertical", "normal")
_PEN_DOWN_AXIS = np.array([0.0, 0.0, -1.0])
# The UR5e's joints reach pi rad/s; planned motion keeps a quarter in reserve.
JOINT_SPEED_LIMIT_RADPS = 0.75 * np.pi
# Joint-space approach and return: the fastest joint's speed and acceleration
# (within the limit above), the smoothing of the profile, and its resolution.
_JOINT_SPEED_RADPS = 2.0
_JOINT_ACCEL_RADPS2 = 6.0
_JOINT_SMOOTHING_S = 0.05
_JOINT_MOVE_SAMPLES = 200
# "Back at the start pose and still": the episode ends within these.
_AT_REST_RAD = 2e-3
_AT_REST_RADPS = 5e-3
# Action: a bounded offset added to the built-in controller's joint targets.
_ACTION_LIMIT_RAD = 0.05
# Reward: 1 while the tip is within 1 mm of its target, fading out over 5 mm.
_REWARD_BOUND_M = 1e-3
_REWARD_MARGIN_M = 5e-3
# The paper or the cap reaches this far beyond the writing area.
_SHEET_BORDER_M = 0.02
# After the plan ends, time allowed to come to rest within the time limit.
_SETTLE_S = 2.0


class WritingTask(composer.Task):
  """Writes `text` on `surface` with a pen, from and back to the start pose.

  Args:
    text: what to write; "\\n" starts a new line.
    surface: a `surfaces.Plane` or `surfaces.Sphere`.
    area: the `layout.WritingArea`; the course brief's by default.
    timing: name of the timing policy, one of `plan.TIMINGS`.
    timing_params: its parameters by short name (`pen_speed`, `pen_accel`,
      `travel_speed`, ...; see `lookahead.BlendedTiming`).
    pen: "vertical" (the brief's) or "normal": the pen axis along the
      surface normal.
    lift_m: pen-up height above the surface, metres.
    damping: damped-least-squares lambda of the IK.
    font: the Latin font, see `glyphs.font_names()`; the default if None.
    height_m: fixed cap height, metres; None fits the text to the area.
    wrap: break lines at spaces to fit the area's width.

  Raises:
    ValueError: for text that cannot be written (empty, unknown characters,
      too large) or settings out of range, before anything is simulated.
  """

  def __init__(self, text, surface, area=None, timing="blended", timing_params=None,
               pen="vertical", lift_m=0.05, damping=0.1, font=None, height_m=None, wrap=False):
    if pen not in PEN_MODES:
      raise ValueError(f"pen must be one of {PEN_MODES}, got {pen!r}")
    self._pen_mode = pen
    policy = plan_lib.make_timing(timing, **(timing_params or {}))
    self._area = area or layout_lib.WritingArea()
    self._surface = surface
    self._text = text
    self._layout = layout_lib.layout_text(text, self._area, height_m=height_m, font=font,
                                          wrap=wrap)
    self._ik = ik_lib.DifferentialIK(damping=damping)

    self._arena = arena_lib.WritingArena()
    self._arm = ur5e.UR5e()
    self._pen = pen_lib.Pen()
    self._arm.attach(self._pen)
    self._arena.attach(self._arm)
    b = _SHEET_BORDER_M
    self._sheet_bounds = (self._area.x_min_m - b, self._area.y_min_m - b,
                          self._area.x_max_m + b, self._area.y_max_m + b)
    if isinstance(surface, surfaces.Plane):
      self._prop = table.Table(surface.height_m, self._sheet_bounds)
    else:
      self._prop = sphere_cap.SphereCap(surface, self._sheet_bounds)
    self._arena.attach(self._prop)
    self.set_timesteps(control_timestep=CONTROL_TIMESTEP_S, physics_timestep=CONTROL_TIMESTEP_S)

    # The plan needs the arm's kinematics, so it is built on a physics of our own.
    # Building it here reports unreachable text before any episode runs.
    scratch = mjcf.Physics.from_mjcf_model(self._arena.mjcf_model)
    self._kinematics = pen_kinematics.PenKinematics(scratch, self._arm.joints, self._pen.tip_site)
    if isinstance(policy, lookahead.BlendedTiming):
      policy = dataclasses.replace(policy, joint_speed_caps=self._joint_speed_caps())
    self._strokes = plan_lib.plan_strokes(self._layout, surface, policy, lift_m=lift_m)
    self._plan = self._build_plan()
    self._bound_physics = None
    self._recorder = ink_lib.TipRecorder()
    self._target_pos = np.zeros(3)
    self._pen_down = False
    self._done = False
    self._task_observables = self._make_observables()

  # -- Composer interface ---------------------------------------------------

  @property
  def root_entity(self):
    return self._arena

  @property
  def task_observables(self):
    return self._task_observables

  def action_spec(self, physics):
    """Offsets (rad) added to the built-in controller's six joint targets.

    Zeros follow the plan, so `action_spec().generate_value()` writes the
    text. Offsets are clipped to +-0.05 rad: enough for a residual policy to
    correct the line, not enough to throw the arm about. The spec is
    unbounded so that its generated value is zeros, not its minimum.
    """
    return specs.Array((6,), np.float64, name="\t".join(j.name for j in self._arm.joints))

  def initialize_episode(self, physics, random_state):
    self._arm.configure_joints(physics, ur5e.START_POSE)
    if self._bound_physics is not physics:
      self._kinematics = pen_kinematics.PenKinematics(physics, self._arm.joints, self._pen.tip_site)
      self._actuator_ids = pen_kinematics.as_slice(physics.bind(self._arm.actuators).element_id)
      self._velocity_lead_s = self._arm.servo_velocity_lead_s(physics)
      self._step_and_lead_s = CONTROL_TIMESTEP_S + self._velocity_lead_s
      self._stiffness = self._arm.servo_stiffness(physics)
      self._data = physics.data.ptr
      self._bound_physics = physics
    self._recorder.clear()
    self._done = False
    self._update_target(0.0)

  def before_step(self, physics, action, random_state):
    data = self._data
    kin = self._kinematics
    # The plan now: the IK closes the error to it and feeds its velocity
    # forward, which lands the tip on the plan's position at the step's end.
    sample = self._update_target(data.time)
    if sample.joint_pos is not None:
      # Joint space: the velocity fed forward as below, and the acceleration
      # too (the torque M qdd it takes, over the servo stiffness).
      torque = np.zeros(physics.model.nv)
      accel = np.zeros(physics.model.nv)
      accel[kin.dof_index] = sample.joint_acc
      mujoco.mj_mulM(physics.model.ptr, data, torque, accel)
      ctrl = (sample.joint_pos + self._step_and_lead_s * sample.joint_vel +
              torque[kin.dof_index] / self._stiffness)
    else:
      q = data.qpos[kin.qpos_index]
      tip_pos, jac_pos, tip_axis, jac_rot = kin.read(data)
      joint_vel = self._ik.joint_velocity(q, tip_pos, jac_pos, sample.tip_pos, sample.tip_vel,
                                          tip_axis, jac_rot, self._pen_axis(sample.tip_pos))
      # Aim at q + dq dt, led by kv/kp dq to feed the velocity forward.
      ctrl = q + self._step_and_lead_s * joint_vel
    if action.any():
      ctrl += np.clip(action, -_ACTION_LIMIT_RAD, _ACTION_LIMIT_RAD)
    data.ctrl[self._actuator_ids] = ctrl

  def after_step(self, physics, random_state):
    data = self._data
    kin = self._kinematics
    tip = data.site_xpos[kin.site_id]
    q = data.qpos[kin.qpos_index]
    qd = data.qvel[kin.dof_index]
    # Positional: this runs every step (fields as in `ink.TipRecorder`).
    self._recorder.append(data.time, tip, self._target_pos, self._pen_down, self._move_index,
                          self._surface.signed_distance(tip), data.site_xmat[kin.site_id, 2::3],
                          q, qd)
    self._done = (data.time >= self._plan.duration_s and
                  np.abs(q - ur5e.START_POSE).max() < _AT_REST_RAD and
                  np.abs(qd).max() < _AT_REST_RADPS)

  def get_reward(self, physics):
    tip = physics.data.site_xpos[self._kinematics.site_id]
    return float(rewards.tolerance(np.linalg.norm(tip - self._target_pos),
                                   bounds=(0.0, _REWARD_BOUND_M), margin=_REWARD_MARGIN_M))

  def should_terminate_episode(self, physics):
    return self._done

  def get_discount(self, physics):
    return 0.0 if self._done else 1.0

  # -- What the task offers a user or a grader ------------------------------

  @property
  def surface(self):
    """The written `Surface`: `project(xy)`, `normal(p)`, `signed_distance(p)`."""
    return self._surface

  @property
  def pen_mode(self):
    """"vertical" or "normal": how the pen axis is held while writing."""
    return self._pen_mode

  @property
  def area(self):
    """The `layout.WritingArea` the ink must stay in."""
    return self._area

  @property
  def sheet_bounds(self):
    """(x_min, y_min, x_max, y_max) of the paper or cap that takes ink, metres."""
    return self._sheet_bounds

  @property
  def layout(self):
    return self._layout

  @property
  def text(self):
    return self._text

  @property
  def plan(self):
    """The episode's `plan.Plan`."""
    return self._plan

  def minimum_time_limit_s(self):
    """The plan's duration plus a little time to settle at the end, seconds."""
    return self._plan.duration_s + _SETTLE_S

  @property
  def arm(self):
    return self._arm

  @property
  def pen(self):
    return self._pen

  def tip_record(self):
    """The per-step record of this episode: see `ink.TipRecorder`."""
    return self._recorder.arrays()

  def ink_polylines(self):
    """The inked polylines so far, (N, 3) arrays in the world frame."""
    record = self._recorder.arrays()
    return ink_lib.ink_polylines(record["tip"], record["surface_distance"], self._sheet_bounds)

  def plan_polylines(self):
    """The planned pen-down polylines, (N, 3) arrays in the world frame."""
    return self._plan.pen_down_polylines()

  # -- Internals --------------------------------------------------------------

  def _pen_axis(self, target):
    """The pen axis wanted at a target: down, or into the surface along its normal."""
    if self._pen_mode == "vertical":
      return _PEN_DOWN_AXIS
    return -self._surface.normal(target)[0]

  def _joint_speed_caps(self):
    """The timing's joint-speed cap: a function of each path, walked in plan order."""
    first = self._surface.project(self._layout.strokes[0].segments[0][0])[0]
    state = {"q": ik_lib.solve(self._kinematics.at, ik_lib.REST_POSE, first, self._pen_axis(first))}

    def caps(points):
      axes = _PEN_DOWN_AXIS if self._pen_mode == "vertical" else -self._surface.normal(points)
      limits, state["q"] = ik_lib.pen_speed_limits(self._kinematics.at, state["q"], points,
                                                    JOINT_SPEED_LIMIT_RADPS, axes)
      return limits
    return caps

  def _build_plan(self):
    """Joins the approach, the strokes and the return into one `Plan`."""
    start, end = self._strokes[0].start, self._strokes[-1].end
    q_first = ik_lib.solve(self._kinematics.at, ik_lib.REST_POSE, start, self._pen_axis(start))
    q_last = ik_lib.solve(self._kinematics.at, q_first, end, self._pen_axis(end))
    return plan_lib.Plan([self._joint_move(ur5e.START_POSE, q_first), *self._strokes,
                          self._joint_move(q_last, ur5e.START_POSE)], clock_s=CONTROL_TIMESTEP_S)

  @staticmethod
  def _joint_move(q_start, q_end):
    """Approach or return: the fastest joint at most _JOINT_SPEED_RADPS, smoothed."""
    distance = float(np.abs(np.asarray(q_end) - q_start).max())
    arc = np.linspace(0.0, distance, _JOINT_MOVE_SAMPLES)
    caps = np.full(len(arc), _JOINT_SPEED_RADPS)
    caps[[0, -1]] = 0.0
    law = lookahead.time_law(arc, lookahead.forward_backward(arc, caps, _JOINT_ACCEL_RADPS2),
                             _JOINT_SMOOTHING_S)
    return plan_lib.JointMove(q_start=np.asarray(q_start), q_end=np.asarray(q_end), law=law)

  def _update_target(self, t):
    """Samples the plan at t; the recorded target is where it will be a step later."""
    self._move_index, sample = self._plan.locate(t)
    if sample.tip_pos is not None:
      self._target_pos = sample.tip_pos + CONTROL_TIMESTEP_S * sample.tip_vel
    else:
      self._target_pos = self._kinematics.tip_at(sample.joint_pos +
                                                 CONTROL_TIMESTEP_S * sample.joint_vel)
    self._pen_down = sample.pen_down
    return sample

  def _make_observables(self):
    items = dict(
        joint_pos=lambda physics: physics.data.qpos[self._kinematics.qpos_index].copy(),
        joint_vel=lambda physics: physics.data.qvel[self._kinematics.dof_index].copy(),
        pen_tip_pos=lambda physics: physics.data.site_xpos[self._kinematics.site_id].copy(),
        pen_target_pos=lambda physics: np.array(self._target_pos),
        pen_down=lambda physics: np.array([float(self._pen_down)]),
        progress=lambda physics: np.array(
            [min(1.0, physics.data.time / self._plan.duration_s)]),
    )
    observables = {}
    for name, function in items.items():
      observables[name] = observable.Generic(function)
      observables[name].enabled = True
    return observables
