"""The writing task: a UR5e writes text with a pen on a surface.

One task class serves the plane and the sphere: they differ only in the
`Surface` and in the prop that carries it (a desk, or a spherical cap),
which the suite's factories hand it with the arena, the arm and the tool.

The plan is sampled at every control step's start. In the built-in mode
(`controller="builtin"`), `before_step` runs the built-in controller toward
that sample (`servo.BuiltinController`) and adds the action, a small
offset, to its servo targets. In the external mode the action is the joint
velocity, and the observations say where the pen should be. `after_step`
records where the simulated tip really was (the ink comes from that record)
and looks for faults (`faults.FaultWatch`).

The writing tool (`tools`: the brief's kinematic pen, a brush, or a sprung
nib in real contact) says where the plan's target goes and what ink the tip
leaves; the placement (`placement`) says where the surface really lies. The
action and the reward are in `actions`. What the task offers a controller, a
user or a grader (the plan, the surface where it lies, the tip's record and
its ink) are its properties and queries below the Composer hooks.
"""

import functools
import math
import operator
import struct

from dm_control import composer
from dm_control import mjcf
from dm_control.composer.observation import observable
import numpy as np

from robowriter_dmc.control import pen_kinematics
from robowriter_dmc.control import servo as controller_lib
from robowriter_dmc.planning import episode
from robowriter_dmc.planning import ik as ik_lib
from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning import offset as offset_lib
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.planning import recorded_timing
from robowriter_dmc.planning.surfaces import projection as projection_lib
from robowriter_dmc.robots import ur5e
from robowriter_dmc.tasks import actions
from robowriter_dmc.tasks import faults as faults_lib
from robowriter_dmc.tasks import ink as ink_lib
from robowriter_dmc.tasks import placement as placement_lib
from robowriter_dmc.tasks import plan_cache
from robowriter_dmc.tasks import plan_clock

CONTROL_TIMESTEP_S = 0.002  # the UR controller's 500 Hz
# The pen-up height above the surface, m (the brief's 5 cm lift).
LIFT_M = 0.05
# "Back at the start pose and still": the episode ends within these.
_AT_REST_RAD = 2e-3
_AT_REST_RADPS = 5e-3
# After the plan ends, time allowed to come to rest within the time limit.
_SETTLE_S = 2.0
# The six servo targets, written into MuJoCo's ctrl every step.
_PACK_CTRL = struct.Struct("6d").pack_into


class WritingTask(composer.Task):
  """Writes `text` on `surface` with a pen, from and back to the start pose.

  The suite's factories make its parts and hand them over, as dm_control's
  `manipulation` tasks are made (`suite`).

  Args:
    text: what to write; "\\n" starts a new line.
    surface: the planned `surfaces.Plane` or `surfaces.Sphere`.
    settings: the task's `settings.TaskSettings`, checked (`options.OPTIONS`
      says what each does). With `surface_jitter` the observation
      `surface_offset`, (5,) (dx, dy, dz, yaw, dr) in m, m, m, rad, m, gives
      each episode's draw; with `contact` the observation `pen_force`, N,
      the nib's force.
    area: the `layout.WritingArea` the text is laid out in.
    arena: the `arena.WritingArena`.
    arm: the `entities.ur5e.UR5e`.
    prop: the `surface_prop.SurfaceProp` whose top face is `surface` (a
      desk with its sheet, or a spherical cap).
    tool: the writing tool (`tools.Ballpoint`, `tools.Brush` or
      `tools.SprungNib`) with its pen, which the task attaches to the arm.
    jitter_bounds: `surface_jitter`'s bounds for this surface's kind
      (`offset.PLANE_JITTER` or `offset.SPHERE_JITTER`).
    drawing: a `drawing.Drawing` or a recorded hand
      (`handwriting.placed.Handwriting`) to write instead of text (`text`
      is then ""), or None.

  Raises:
    ValueError: for text that cannot be written (empty, unknown characters,
      too large, out of reach), before anything is simulated.
  """

  def __init__(self, text, surface, settings, *, area, arena, arm, prop, tool, jitter_bounds,
               drawing=None):
    self._settings = settings
    self._axis_mode = "normal" if settings.pen == "brush" else settings.pen
    # `_pen_axis`'s: the one axis of "vertical", else the last target's (see there).
    self._vertical_axis = (episode.pen_axes("vertical", surface, None)
                           if self._axis_mode == "vertical" else None)
    self._axis_target = self._axis = None
    self._external = settings.controller == "external"
    self._timing = tool.timing_for(
        plan_lib.make_timing(settings.timing, **settings.timing_params), LIFT_M)
    self._area, self._surface, self._text = area, surface, text
    self._drawing, self._file_order_plan = drawing, None
    self._layout = drawing.layout if drawing is not None else layout_lib.layout_text(
        text, area, height_m=settings.height_m, font=settings.font, wrap=settings.wrap)
    self._ik = ik_lib.DifferentialIK(rest_pose=episode.rest_pose(surface),
                                     damping=settings.damping)

    self._arena, self._arm, self._prop, self._tool = arena, arm, prop, tool
    self._pen = tool.pen
    self._arm.attach(self._pen)
    self._arena.attach(self._arm)
    self._placement = placement_lib.SurfacePlacement(
        surface, area.centre, prop.sheet_bounds, settings.surface_offset,
        jitter_bounds if settings.surface_jitter else None)
    self._prop.attach_to(self._arena)
    self.set_timesteps(control_timestep=CONTROL_TIMESTEP_S, physics_timestep=CONTROL_TIMESTEP_S)
    self._action_spec = actions.action_spec(self._external, [j.name for j in self._arm.joints])

    # The plan needs the arm's kinematics, so it is built on a physics of our own.
    # Building it here reports unreachable text before any episode runs.
    scratch = mjcf.Physics.from_mjcf_model(self._arena.mjcf_model)
    self._kinematics = pen_kinematics.PenKinematics(scratch, self._arm.joints, self._pen.tip_site)
    self._model_digest = plan_cache.model_digest(scratch.model.ptr)
    self._planned = self._plan_of(self._layout)
    self._plan = self._planned  # this episode's: carried to where the sheet was found
    self._located = None
    self._tool.prepare(self._planned, surface, self._pen_axis, LIFT_M, CONTROL_TIMESTEP_S)
    self._bound_physics = None
    self._recorder = ink_lib.TipRecorder()
    self._clock = plan_clock.PlanClock(self._plan, tool, self._pen_axis, CONTROL_TIMESTEP_S)
    self._done = False
    self._fault = None
    self._task_observables = self._make_observables()

  # -- Composer interface ---------------------------------------------------

  @property
  def root_entity(self):
    return self._arena

  @property
  def task_observables(self):
    return self._task_observables

  def action_spec(self, physics):
    """Six numbers, one per joint (the spec's name lists them, tab-separated).

    Built-in mode: offsets (rad, within +-0.05) added to the controller's
    joint targets: enough for a residual policy to correct the line, not
    enough to throw the arm about. External mode: joint velocities (rad/s,
    within the UR5e's +-pi). Either way `np.zeros(spec.shape)` follows the
    plan (in the external mode, only while the policy is `policies.builtin`).
    Values past the bounds are clipped; NaN, infinities, another shape or a
    non-numeric type are a ValueError.
    """
    return self._action_spec

  def after_compile(self, physics, random_state):
    self._bind(physics)  # before the observables are first read

  def initialize_episode(self, physics, random_state):
    self._arm.configure_joints(physics, ur5e.START_POSE)
    if self._bound_physics is not physics:
      self._bind(physics)
    self._placement.new_episode(physics, self._prop, self._watch, random_state)
    written_on = self._surface
    if self._settings.locate:
      written_on = self._find_sheet(physics)
    self._recorder.clear()
    self._watch.reset()
    self._controller.reset()
    self._tool.reset(written_on)
    self._done = False
    self._fault = None
    self._clock.start(self._plan, self._kinematics.at)
    self._tool_sample = self._tool.command(self._clock.sample, 0.0)

  def before_step(self, physics, action, random_state):
    action = actions.checked(action, self._action_spec)
    data = self._data
    q = self._joint_pos.tolist()
    # `servo.servo_targets` in plain floats, the same sums (numpy's are elementwise): it runs
    # every step, on six numbers.
    if self._external:
      ctrl = [p + s * v for p, s, v in zip(q, self._step_and_lead, action.tolist())]
    else:
      joint_vel = self._controller.velocities(self._model, data, self._tool_sample)
      ctrl = [p + s * v for p, s, v in zip(q, self._step_and_lead, joint_vel)]
      if action is not actions.ZEROS:  # the offsets a policy adds
        ctrl = [c + a for c, a in zip(ctrl, action.tolist())]
    _PACK_CTRL(self._ctrl, 0, *ctrl)  # into MuJoCo's ctrl, as numpy would from the list

  def after_step(self, physics, random_state):
    data = self._data
    tip = self._tip
    distance = float(self._placement.surface.signed_distance(tip))
    fault = self._watch.check(data, distance, tip)
    if fault is not None and fault.kind == "physics_diverged":
      # MuJoCo has reset the state: there is nothing true left to record.
      self._fault, self._done = fault, True
      return
    ink_width, press, force = self._tool.touch(distance)
    clock = self._clock
    clock.advance()
    q, qd = self._joint_pos, self._joint_vel
    over_sheet = bool(ink_width or self._prop_follows) and self._placement.on_sheet(tip)
    if not over_sheet:
      ink_width = 0.0
    # Positional: this runs every step (fields as in `ink.TipRecorder`).
    self._recorder.append(data.time, tip, clock.target_pos, clock.pen_down, clock.move_index,
                          distance, self._tip_axis, q, qd, ink_width, press, force)
    if fault is not None:
      self._fault, self._done = fault, True
      return
    self._tool_sample = self._tool.command(clock.sample, clock.time_s)  # from this step's touch
    if self._prop_follows:  # what the nib touches in the next step, under it (the sphere's patch)
      self._prop.follow(physics, self._placement.surface, tip, distance, over_sheet)
    self._done = (clock.finished and
                  np.abs(q - ur5e.START_POSE).max() < _AT_REST_RAD and
                  np.abs(qd).max() < _AT_REST_RADPS)

  def get_reward(self, physics):
    """1 within 1 mm of the target, a Gaussian tail beyond: 0.1 at 6 mm, 1e-4 at 15 mm."""
    (x, y, z), (tx, ty, tz) = self._tip.tolist(), self._clock.target_pos.tolist()
    return actions.tracking_reward(math.sqrt((x - tx)**2 + (y - ty)**2 + (z - tz)**2))

  def should_terminate_episode(self, physics):
    return self._done

  def end_episode(self, fault):
    """Ends the episode now with `fault` (a `faults.Fault`), found outside the task.

    The grader does so when a policy fails (`faults.POLICY_FAULT_KINDS`): the
    record stops where the fault was found, and the report says why.
    """
    self._fault, self._done = fault, True

  def get_discount(self, physics):
    return 0.0 if self._done else 1.0

  @property
  def visualize_reward(self):
    """Always False: the scene is not coloured by reward (`suite.NO_REWARD_VIZ` has the tasks)."""
    return False

  @visualize_reward.setter
  def visualize_reward(self, value):
    if value:
      raise ValueError("the robowriter tasks do not colour the scene by reward (they are in "
                       "dm_control.suite.NO_REWARD_VIZ); the ink shows how the pen did")

  # -- What the task offers a controller, a user or a grader ------------------

  def minimum_time_limit_s(self):
    """The plan's duration plus a little time to settle at the end, seconds."""
    return self._plan.duration_s + _SETTLE_S

  @property
  def settings(self):
    """The task's `settings.TaskSettings`."""
    return self._settings

  @property
  def controller(self):
    """"builtin" or "external": what moves the arm."""
    return self._settings.controller

  @property
  def pen_mode(self):
    """"vertical", "normal" or "brush": the tool, and how its axis is held while writing."""
    return self._settings.pen

  @property
  def pen_force_setpoint_n(self):
    """The pen force held while writing, N, with contact; None for a kinematic tool."""
    return self._tool.setpoint_n

  @property
  def fault(self):
    """The `faults.Fault` that ended this episode early, or None."""
    return self._fault

  @property
  def text(self):
    """The text written."""
    return self._text

  @property
  def layout(self):
    """The text laid out, or the drawing: the `layout.Layout` of strokes the plan writes."""
    return self._layout

  @property
  def drawing(self):
    """The `drawing.Drawing` or recorded hand (`Handwriting`) written, or None for text."""
    return self._drawing

  def file_order_plan(self):
    """A drawing's episode planned in its file's own stroke order; None for text or a hand.

    Not written: the report compares its pen-up travel with the plan's
    (the strokes as vpype ordered them). Planned once, when first asked. A
    recorded hand is written in its own order: it has no other.
    """
    file_order = getattr(self._drawing, "file_order", None)
    if file_order is not None and self._file_order_plan is None:
      self._file_order_plan = self._plan_of(file_order)
    return self._file_order_plan

  @property
  def replay_time_scale(self):
    """How many times slower than recorded a hand is replayed (timing "recorded"), or None.

    One factor K >= 1 for every stroke that has its times: the smallest that
    keeps the arm within its limits (`recorded_timing`).
    """
    return recorded_timing.time_scale_of(self._planned.moves)

  @property
  def area(self):
    """The `layout.WritingArea` the ink must stay in."""
    return self._area

  @property
  def plan(self):
    """The episode's `plan.Plan`."""
    return self._plan

  @property
  def plan_sample(self):
    """The plan's `PlanSample` now (at `plan_time_s`)."""
    return self._clock.sample

  @property
  def plan_time_s(self):
    """The plan's clock, s: the physics' time, less what strokes have waited for the nib.

    With contact, a stroke starts once the nib touches (`tools.SprungNib.holds`):
    over a surface lower than planned the clock waits at the end of the descent
    while the nib seeks it. Otherwise the two clocks agree.
    """
    return self._clock.time_s

  @property
  def tool_sample(self):
    """The `PlanSample` now as the writing tool has the controller follow it.

    The kinematic pen's is `plan_sample`; the brush's is pressed its planned
    depth into the surface, the sprung nib's by the depth its force
    controller asks for (in either controller mode: the external mode's
    `policies.builtin` follows it too).
    """
    return self._tool_sample

  @property
  def kinematics(self):
    """The pen tip's kinematics: `kinematics.at(q) -> (tip, jac_pos, pen_axis, jac_rot)`."""
    return self._kinematics

  @property
  def builtin_controller(self):
    """The `servo.BuiltinController` bound to the current physics (after a reset)."""
    return self._controller

  @property
  def arm(self):
    """The `entities.ur5e.UR5e`."""
    return self._arm

  @property
  def pen(self):
    """The `entities.pen.Pen` on the arm's flange."""
    return self._pen

  @property
  def prop(self):
    """The `surface_prop.SurfaceProp` that carries the written surface."""
    return self._prop

  @property
  def fault_watch(self):
    """The `faults.FaultWatch` that looks for faults after each step (bound after a reset)."""
    return self._watch

  @property
  def surface(self):
    """The planned `Surface`: `project(xy)`, `normal(p)`, `signed_distance(p)`."""
    return self._surface

  @property
  def actual_surface(self):
    """The `Surface` where it lies this episode: `surface` moved by `surface_offset`."""
    return self._placement.surface

  @property
  def surface_offset(self):
    """This episode's `offset.SurfaceOffset` of the surface from where it is planned."""
    return self._placement.offset

  @property
  def located_offset(self):
    """With `locate`, the `offset.SurfaceOffset` the camera found this episode; else None."""
    return self._located

  @property
  def sheet_bounds(self):
    """(x_min, y_min, x_max, y_max) of the paper or cap that takes ink, metres, in its own
    frame (`to_sheet_frame`; the world's while the surface is where it is planned)."""
    return self._prop.sheet_bounds

  def to_sheet_frame(self, points):
    """(N, 3) world points in the sheet's (or cap's) own frame: where they are on the material."""
    return self._placement.to_sheet_frame(points)

  def on_layout(self, points):
    """(N, 2) where (N, 3) world points lie on the layout plane, in the sheet's frame: (x, y)
    seen from above on the plane and the sphere, (u, v) across a standing mug's projection."""
    return projection_lib.layout_points(self._surface, self.to_sheet_frame(points))

  def plan_polylines(self):
    """The planned pen-down polylines, (N, 3) arrays in the world frame (for the surface
    where it is planned; `expected_polylines` carries them to where it lies)."""
    return self._planned.pen_down_polylines()

  def expected_polylines(self):
    """The planned pen-down polylines carried with the surface: where the ink belongs, (N, 3)."""
    return [self._placement.carried(p) for p in self._planned.pen_down_polylines()]

  def tip_record(self):
    """The per-step record of this episode: see `ink.TipRecorder`."""
    return self._recorder.arrays()

  def ink_polylines(self):
    """The inked polylines so far, (N, 3) arrays in the world frame, on the surface."""
    points, _, width = self.inked_since(0)
    return [points[start:stop].copy() for start, stop in ink_lib.ink_runs(width)]

  def ink_widths(self):
    """The ink's width along each of `ink_polylines()`, point for point: (N,) arrays, metres."""
    (width,) = self._recorder.since(0, "ink_width")
    return [width[start:stop].copy() for start, stop in ink_lib.ink_runs(width)]

  def inked_since(self, step):
    """Where the tool met the surface, whether it inked and the ink's width, from `step` on.

    Returns:
      points: (K, 3) positions, m, a view valid until the next step: the
        tips, or for a brush (pressed in by design) the tips moved back onto
        the surface along its normal (`tool_points`).
      inked: (K,) bool, as in `ink_polylines`.
      width: (K,) the ink's width, m (0 where none), a view as `points`.
    """
    tip, width, distance = self._recorder.since(step, "tip", "ink_width", "surface_distance")
    return self.tool_points(tip, distance), width > 0, width

  def tool_points(self, tip, distance_m):
    """Where the tool meets the surface for (N, 3) recorded tips `distance_m` (N,) above it."""
    return self._tool.ink_points(tip, distance_m, self._placement.surface)

  # -- Internals --------------------------------------------------------------

  def _bind(self, physics):
    """Caches what each step needs of a (newly compiled) physics."""
    self._kinematics = pen_kinematics.PenKinematics(physics, self._arm.joints, self._pen.tip_site)
    self._step_and_lead_s = CONTROL_TIMESTEP_S + self._arm.servo_velocity_lead_s(physics)
    self._step_and_lead = self._step_and_lead_s.tolist()
    self._controller = controller_lib.BuiltinController(
        self._kinematics, self._ik, self._pen_axis, self._step_and_lead_s,
        self._arm.servo_stiffness(physics), CONTROL_TIMESTEP_S)
    # The nib touches the surface by design: the tip's depth is checked instead.
    pen_body = self._pen.body_geoms
    arm = self._arm.mjcf_model.find_all("geom", exclude_attachments=True)
    self._watch = faults_lib.FaultWatch(
        physics, [*arm, *pen_body], {**self._arena.solids, **self._prop.solids},
        self._prop.material_bounds, (ur5e.START_POSE, episode.rest_pose(self._surface)),
        self._kinematics.qpos_index)
    self._tip_site_id = int(physics.bind(self._pen.nib_tip_site).element_id)
    self._tool.bind(physics)
    self._prop_follows = self._prop.follows
    self._model = physics.model.ptr
    self._data = data = physics.data.ptr
    # Views of MuJoCo's state, made once: MuJoCo writes each step's into the same memory.
    kin = self._kinematics
    if not (isinstance(kin.qpos_index, slice) and isinstance(kin.dof_index, slice)):
      raise ValueError("the arm's joints must be consecutive in the model's qpos and dofs")
    actuators = pen_kinematics.as_slice(physics.bind(self._arm.actuators).element_id)
    if not isinstance(actuators, slice):
      raise ValueError("the arm's actuators must be consecutive in the model's")
    self._ctrl = data.ctrl[actuators]  # the servo targets' view
    self._joint_pos, self._joint_vel = data.qpos[kin.qpos_index], data.qvel[kin.dof_index]
    self._tip = data.site_xpos[self._tip_site_id]
    self._tip_axis = data.site_xmat[kin.site_id, 2::3]  # the pen's axis: the site's z column
    self._observations.bind(self._joint_pos, self._joint_vel, self._tip)
    self._bound_physics = physics

  def _find_sheet(self, physics):
    """Finds the sheet in the `top_down` camera's image and carries the plan there.

    Returns:
      The surface where the sheet was found.
    """
    # Here, not with the package: scikit-image and scipy's optimiser cost 0.4 s to import, in
    # every process (a batch's rows, a policy's worker), and only `locate="camera"` needs them.
    from robowriter_dmc.perception import sheet as sheet_lib
    physics.forward()
    x_min, y_min, x_max, y_max = self._prop.sheet_bounds
    height = self._surface.height_m
    pose, _ = sheet_lib.locate(physics, (x_max - x_min, y_max - y_min), height)
    cx, cy = self._area.centre
    self._located = offset_lib.SurfaceOffset(pose.x_m - cx, pose.y_m - cy, pose.z_m - height,
                                             pose.yaw_rad)
    found = self._located.moved(self._surface, self._area.centre)
    self._plan = episode.carried_plan(self._planned, self._located, self._area.centre, found,
                                      self._axis_mode, self._kinematics.at, CONTROL_TIMESTEP_S)
    return found

  def _plan_of(self, layout):
    """The episode's `plan.Plan` that writes `layout` where the surface is planned."""
    key = (plan_cache.strokes_digest(layout), self._model_digest, self._surface,
           self._axis_mode, self._timing, LIFT_M, CONTROL_TIMESTEP_S)
    return plan_cache.planned(key, lambda: episode.plan_episode(
        layout, self._surface, self._axis_mode, self._timing, self._kinematics.at,
        lift_m=LIFT_M, clock_s=CONTROL_TIMESTEP_S))

  def _pen_axis(self, target):
    """The pen axis wanted at a target: down, or into the surface along its normal.

    It runs twice a step, for the plan's clock and for the controller, most
    often on the same target: "vertical" has one axis for every target (the
    array `episode.pen_axes` gives each time), and otherwise the last answer
    is kept for a target that cannot change (the plan's read-only rows).
    """
    if self._vertical_axis is not None:
      return self._vertical_axis
    if target is self._axis_target:
      return self._axis
    axis = episode.pen_axes(self._axis_mode, self._surface, target)
    if not target.flags.writeable:
      self._axis_target, self._axis = target, axis
    return axis

  def _make_observables(self):
    self._observations = _Observations(
        self._clock, self._tool if self._tool.setpoint_n is not None else None,
        self._placement if self._placement.jitter_bounds is not None else None)
    observables = {}
    for name in self._observations.names:
      observables[name] = _Observable(self._observations, name)
      observables[name].enabled = True
    return observables


class _Observations:
  """The task's observations, each on its own (`read_one`) or all at once (`read`).

  They read views of the MjData the task has bound (the physics' own,
  `bind`): through the physics wrapper each read costs several times more,
  every step. `read` makes a step's observations in one go: the numbers written
  into one new float64 array, each observation a view of its part, the
  same numbers `read_one` gives (tests/tasks/test_observations.py checks
  it every step). The environment's updater calls it instead of each
  observable's callable when it observes all of them
  (`dm_control_compat._QuickUpdater`).

  Args:
    clock: the task's `plan_clock.PlanClock`.
    tool: the writing tool, if its force is observed (`pen_force`), else None.
    placement: the `placement.SurfacePlacement`, if its draw is observed
      (`surface_offset`), else None.
  """

  _WIDTHS = dict(joint_pos=6, joint_vel=6, pen_tip_pos=3, pen_target_pos=3, pen_target_vel=3,
                 pen_target_axis=3, pen_down=1, progress=1, pen_force=1, surface_offset=5)

  def __init__(self, clock, tool, placement):
    self._clock, self._tool, self._placement = clock, tool, placement
    one = dict(
        joint_pos=lambda: self._joint_pos.copy(),
        joint_vel=lambda: self._joint_vel.copy(),
        pen_tip_pos=lambda: self._tip.copy(),
        pen_target_pos=lambda: np.array(clock.target_pos),
        pen_target_vel=lambda: np.array(clock.target_vel),
        pen_target_axis=lambda: np.array(clock.target_axis),
        pen_down=lambda: np.array([float(clock.pen_down)]),
        progress=lambda: np.array([clock.progress]),
    )
    if tool is not None:
      one["pen_force"] = lambda: np.array([tool.force_n])
    if placement is not None:
      # The episode's draw: from reset to reset the first observation differs.
      one["surface_offset"] = lambda: np.array(placement.offset.as_tuple())
    self._one = one
    self.names = tuple(one)
    parts, start = [], 0
    for name in self.names:
      parts.append(slice(start, start + self._WIDTHS[name]))
      start += self._WIDTHS[name]
    self._size = start
    self._views = operator.itemgetter(*parts)  # each observation's view, in one call
    self._pack = struct.Struct(f"{start}d").pack_into

  def bind(self, joint_pos, joint_vel, tip):
    """Reads the arm's joints and the tip from these views of MuJoCo's state from now on."""
    self._joint_pos, self._joint_vel, self._tip = joint_pos, joint_vel, tip

  def read_one(self, name):
    """The observation `name` now: a new array."""
    return self._one[name]()

  def read(self):
    """{name: observation} now, in `names`' order: views of one new array."""
    clock = self._clock
    extra = []
    if self._tool is not None:
      extra.append(self._tool.force_n)
    if self._placement is not None:
      extra += self._placement.offset.as_tuple()
    values = np.empty(self._size)
    self._pack(values, 0, *self._joint_pos.tolist(), *self._joint_vel.tolist(),
               *self._tip.tolist(), *clock.target_pos.tolist(), *clock.target_vel.tolist(),
               *clock.target_axis.tolist(), float(clock.pen_down), clock.progress, *extra)
    views = self._views(values)
    # Constant keys: the dict is made at its size at once (`dict(zip(...))` grows it as it goes).
    observations = {"joint_pos": views[0], "joint_vel": views[1], "pen_tip_pos": views[2],
                    "pen_target_pos": views[3], "pen_target_vel": views[4],
                    "pen_target_axis": views[5], "pen_down": views[6], "progress": views[7]}
    if len(views) > 8:
      observations.update(zip(self.names[8:], views[8:]))
    return observations


class _Observable(observable.Observable):
  """One of the task's observations: a new float64 array each call.

  `observable.Generic` calls its function through a lambda of its own, with
  the physics; these read the MjData the task has bound, so the updater
  calls `read_one` itself. `returns_new_array` tells the environment's
  updater that the value needs no copy, and `observations` that it may read
  them all at once.
  """

  returns_new_array = True

  def __init__(self, observations, name):
    super().__init__(update_interval=1, buffer_size=None, delay=None, aggregator=None,
                     corruptor=None)
    self.observations, self._name = observations, name

  def _callable(self, physics):
    del physics  # the task's bound MjData is the physics' own
    return functools.partial(self.observations.read_one, self._name)
