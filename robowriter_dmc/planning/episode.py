"""The episode's plan: from the start pose to the first stroke, the strokes, and back.

The strokes are planned by `plan.plan_strokes` under the timing policy; the
look-ahead timing also gets the joints' rates along each path, from the
task Jacobian walked in plan order (`ik.joint_rates`), which bind its
profile to the joints' speed and acceleration limits, and so does the
recorded timing, whose replayed strokes are then all slowed by one factor
(`recorded_timing.uniformly`). The approach and
the return are straight lines in joint space between the start pose and IK
solutions near the brief's rest pose, each time-optimal under the joints'
limits.
"""

import dataclasses

import numpy as np

from robowriter_dmc.planning import ik as ik_lib
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.planning import recorded_timing
from robowriter_dmc.planning.surfaces import plane as plane_lib
from robowriter_dmc.planning.surfaces import projection as projection_lib
from robowriter_dmc.robots import ur5e

PEN_MODES = ("vertical", "normal")
# Planned writing keeps a quarter of the UR5e's joint speed in reserve.
JOINT_SPEED_LIMIT_RADPS = 0.75 * ur5e.JOINT_SPEED_LIMIT_RADPS
# Joint-space approach and return: the fastest joint's speed and acceleration
# (the motion is fed forward exactly, so it may come closer to the limits than
# the writing does: the servos overshoot the planned acceleration by 1 %), the
# smoothing of the profile, and its resolution.
JOINT_MOVE_SPEED_RADPS = 0.9 * ur5e.JOINT_SPEED_LIMIT_RADPS
JOINT_MOVE_ACCEL_RADPS2 = 0.95 * ur5e.JOINT_ACCEL_LIMIT_RADPS2
_JOINT_SMOOTHING_S = 0.01
_JOINT_MOVE_SAMPLES = 200
# With the pen along a curved surface's normal the plan keeps the joints' acceleration this much
# further from the limit: the arm's spin about the pen, which the controller's posture task
# moves and the plan's walk does not, couples into the wrist there, and the joints accelerated
# up to 1.2 times as hard as planned on the spheres' hops.
_TURNING_AXIS_RESERVE = 0.85
_PEN_DOWN_AXIS = np.array([0.0, 0.0, -1.0])


def pen_axes(pen_mode, surface, points):
  """The pen axis wanted at (N, 3) points (or one (3,) point): down, or into the surface.

  "vertical" is along the surface's projection: straight down, but for a surface
  written along another direction (a standing mug's side, from the arm).

  "normal" is into the surface: on a mesh (and a moved one) along the normal where the
  point's ray meets it (`MeshSurface.normal_under`), elsewhere along the surface's `normal`
  (the plane's, the sphere's and the cylinder's are exact and smooth off the surface, a pen-up
  hop's 5 cm). The two agree on the surface; off a mesh the closest point's normal turns in
  bursts, and its per-step form another way, so the arm's joint-speed caps, planned on the
  one, did not hold for the controller following the other.
  """
  if pen_mode == "vertical":
    along = projection_lib.of(surface)
    return _PEN_DOWN_AXIS if along.is_down else along.d
  if np.ndim(points) == 1:  # the per-step case
    return -getattr(surface, "normal_under_at", surface.normal_at)(points)
  return -getattr(surface, "normal_under", surface.normal)(points)


def rest_pose(surface):
  """The IK's posture for `surface`: `ur5e.REST_POSE` over a surface written from above, else
  `ur5e.LEVEL_REST_POSE` (the pen level, as a standing mug's side is written)."""
  return ur5e.REST_POSE if projection_lib.of(surface).is_down else ur5e.LEVEL_REST_POSE


def plan_episode(layout, surface, pen_mode, timing, kinematics, lift_m, clock_s):
  """The whole episode as one `plan.Plan`.

  Args:
    layout: the `layout.Layout` to write.
    surface: the `Surface` it is written on.
    pen_mode: one of `PEN_MODES`.
    timing: the timing policy (`lookahead.BlendedTiming`,
      `recorded_timing.RecordedTiming` or `timing.MinJerkTiming`).
    kinematics: function q -> (tip_pos, jac_pos, pen_axis, jac_rot).
    lift_m: pen-up height above the surface, metres.
    clock_s: the control step, seconds (the plan is tabulated on it).

  Raises:
    ValueError: if a stroke is out of the arm's reach.
  """
  if isinstance(timing, lookahead.BlendedTiming):
    accel = timing.joint_accel_radps2
    if pen_mode == "normal" and not isinstance(surface, plane_lib.Plane):
      accel *= _TURNING_AXIS_RESERVE
    timing = dataclasses.replace(
        timing, joint_rates=_joint_rates(layout, surface, pen_mode, kinematics),
        joint_accel_radps2=accel)
  strokes = plan_lib.plan_strokes(layout, surface, timing, lift_m=lift_m)
  if isinstance(timing, recorded_timing.RecordedTiming):
    strokes, _ = recorded_timing.uniformly(strokes, timing.time_scale)
  return _from_start_and_back(strokes, surface, pen_mode, kinematics, clock_s)


def _joint_rates(layout, surface, pen_mode, kinematics):
  """The timing's joint rates (`ik.joint_rates`): a function of each path, walked in plan order."""
  first = surface.project(layout.strokes[0].segments[0][0])[0]
  rest = rest_pose(surface)
  state = {"q": ik_lib.solve(kinematics, rest, first, pen_axes(pen_mode, surface, first),
                             rest_pose=rest)}

  def rates(points):
    found, state["q"] = ik_lib.joint_rates(kinematics, state["q"], points,
                                           pen_axes(pen_mode, surface, points))
    return found
  return rates


def _joint_move(q_start, q_end):
  """Approach or return: time-optimal in joint space, then smoothed.

  A straight line, the fastest joint at its speed and acceleration limits
  (`JOINT_MOVE_SPEED_RADPS`, `JOINT_MOVE_ACCEL_RADPS2`) and the others in
  step: with every joint under the same limits, no motion between the two
  poses at rest is faster than the fastest joint's own bang-coast-bang. The
  smoothing (two moving averages of `_JOINT_SMOOTHING_S`) bounds the jerk and
  keeps the acceleration within the limit (it averages it).
  """
  distance = float(np.abs(np.asarray(q_end) - q_start).max())
  arc = np.linspace(0.0, distance, _JOINT_MOVE_SAMPLES)
  caps = np.full(len(arc), JOINT_MOVE_SPEED_RADPS)
  caps[[0, -1]] = 0.0
  law = lookahead.time_law(arc, lookahead.forward_backward(arc, caps, JOINT_MOVE_ACCEL_RADPS2),
                           _JOINT_SMOOTHING_S)
  return plan_lib.JointMove(q_start=np.asarray(q_start), q_end=np.asarray(q_end), law=law)


def carried_plan(plan, offset, pivot_xy, surface, pen_mode, kinematics, clock_s):
  """The episode's `plan` for a surface found moved by `offset`: every stroke carried with it.

  The strokes keep their timing (a rigid motion keeps lengths and turns);
  the approach and the return are solved again for the carried first and
  last points.

  Args:
    plan: the `plan.Plan` from `plan_episode`.
    offset: the `offset.SurfaceOffset` the surface was found at.
    pivot_xy: (x, y) the yaw turns about, m.
    surface: the surface where it was found (for the pen axis there).
    pen_mode: one of `PEN_MODES`.
    kinematics: function q -> (tip_pos, jac_pos, pen_axis, jac_rot).
    clock_s: the control step, s.
  """
  strokes = [dataclasses.replace(m, points=offset.apply(m.points, pivot_xy))
             for m in plan.moves[1:-1]]
  return _from_start_and_back(strokes, surface, pen_mode, kinematics, clock_s)


def _from_start_and_back(strokes, surface, pen_mode, kinematics, clock_s):
  """The `plan.Plan` of `strokes` with the approach from and the return to the start pose."""
  start, end = strokes[0].start, strokes[-1].end
  rest = rest_pose(surface)
  q_first = ik_lib.solve(kinematics, rest, start, pen_axes(pen_mode, surface, start),
                         rest_pose=rest)
  q_last = ik_lib.solve(kinematics, q_first, end, pen_axes(pen_mode, surface, end),
                        rest_pose=rest)
  return plan_lib.Plan([_joint_move(ur5e.START_POSE, q_first), *strokes,
                        _joint_move(q_last, ur5e.START_POSE)], clock_s=clock_s)
