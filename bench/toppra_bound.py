"""A lower bound on the pen-down writing time: TOPP-RA on the planned pen paths.

    .venv/bin/python bench/toppra_bound.py

For each task with its default content, prints the number of strokes, the
pen-down length, the time the task's plan (its default timing) spends with
the pen down, and the time-optimal (TOPP-RA, `toppra`) time of the same
pen-down paths under a pen speed limit, a pen acceleration limit and a joint
speed limit: no speed profile that keeps within those limits writes the
strokes faster. Also the tighter "octagon" bound (`stroke_profile`'s
`rotated_boxes=1`), how far the interpolated joint paths put the tip from the
polyline, and the wall times.

From a bench script (run from the repository's root):

    from bench import toppra_bound
    strokes = toppra_bound.plan_joint_paths("plane_text")
    toppra_bound.path_time_lower_bound(strokes, 0.15, 1.0, 0.8 * np.pi)

How the path is posed to TOPP-RA: the tip polyline p (sampled every ~0.5 mm)
and its arc length s become one geometric path in a combined coordinate space,

    x(s) = [p_x, p_y, p_z, s, q_1, ..., q_6],

interpolated through every sample by `toppra.SplineInterpolator` (a cubic
spline in s, not-a-knot). The s coordinate is linear in s (a cubic spline
reproduces linear data exactly), so its rate is the path speed ds/dt: the pen
speed along the planned polyline. The limits are boxes on the components of
dx/dt and d^2x/dt^2:

    |dx/dt|     <= [inf, inf, inf, v_max, qd_max x 6]
    |d^2x/dt^2| <= [a_max, a_max, a_max, inf, inf x 6]

Corners: the polyline is taken as sampled, corners and all, with no rounding
of our own. The spline through the 0.5 mm samples turns a corner within about
one sample, so its curvature there is large but finite (up to ~7000 1/m, a
radius of 0.15 mm, on the default texts) and the pen slows to about
sqrt(a_max r), ~1 cm/s, where on the exact polyline it would have to stop.
Near sharp corners the spline overshoots by up to ~0.08 mm and |dp/ds| ranges
over ~0.4 to 1.35 (`spline_deviation`); the speed limit applies to ds/dt,
exact on the polyline, and near corners the speed is far below v_max anyway.

Gridpoints: every sample is one (the spline's curvature, linear in s between
knots, peaks there) plus evenly spaced ones between, 8 and then 16 per
sample, and the two times are extrapolated to the continuous limit: TOPP-RA's
time falls by ~8% on text from 1 to 32 gridpoints per sample, halving its
excess with each doubling (see `stroke_time_lower_bound`).

What it bounds: motions along these exact sampled paths. The samples'
polygonal corners (Hershey's glyphs are polygons) count as corners here; a
timing that reads them as the curves they stand for (a curvature averaged
over a few mm) and lets the tracking round them is not bounded by this, and
can come out faster: the bound drops by ~23% on `plane_text` if the spline
runs through every 3 mm instead of every 0.5 mm.
"""

import dataclasses
import time

import numpy as np
import toppra
from toppra import algorithm as toppra_algorithm
from toppra import constraint as toppra_constraint

import robowriter_dmc
from robowriter_dmc.control import pen_kinematics
from robowriter_dmc.planning import episode
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import ik
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.robots import ur5e

_PEN_DOWN_AXIS = np.array([0.0, 0.0, -1.0])
_NUM_JOINTS = 6
# Samples closer than this (m) are repeats: the spline needs strictly
# increasing arc length.
_REPEAT_M = 1e-9
# A stroke shorter than this (m) takes no time: nothing to parameterise.
_MIN_LENGTH_M = 1e-6
# TOPP-RA gridpoints per 0.5 mm sample (and twice as many for the
# extrapolation): fine enough that the extrapolated time has settled.
_GRID_PER_SAMPLE = 8
# IK subsample: at most this far apart along the path (m), and close enough
# that the chord between two solved samples stays this near the polyline (m).
_IK_STEP_M = 0.005
_IK_TOLERANCE_M = 5e-5
# The benchmark's limits. The plans' own timings have their own defaults.
_PEN_SPEED_MPS = 0.15
_PEN_ACCEL_MPS2 = 1.0
_JOINT_SPEED_RADPS = 0.8 * np.pi
_TASKS = ("plane_name", "plane_text", "sphere_name", "sphere_text")


@dataclasses.dataclass(frozen=True)
class StrokeProfile:
  """The time-optimal motion along one stroke, at TOPP-RA's gridpoints.

  Attributes:
    duration_s: the minimum time, rest to rest, seconds.
    t: (K,) time at each gridpoint, s (t[0] = 0, t[-1] = duration_s).
    s: (K,) arc length along the tip polyline, m.
    sdot: (K,) pen speed ds/dt, m/s (0 at both ends).
    tip_accel_max_mps2: largest norm of the tip's acceleration at the
      gridpoints, m/s^2: up to sqrt(3) a_max, since only its components are
      limited.
  """
  duration_s: float
  t: np.ndarray
  s: np.ndarray
  sdot: np.ndarray
  tip_accel_max_mps2: float


def _arc_length_samples(points, joint_path):
  """Arc length (N,), points and joint path with repeated samples dropped."""
  points = np.asarray(points, dtype=float)
  joint_path = np.asarray(joint_path, dtype=float)
  if points.ndim != 2 or points.shape[1] != 3:
    raise ValueError(f"points must be (N, 3), got {points.shape}")
  if joint_path.shape != (len(points), _NUM_JOINTS):
    raise ValueError(f"joint_path must be ({len(points)}, {_NUM_JOINTS}), got {joint_path.shape}")
  steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
  keep = np.concatenate([[True], steps > _REPEAT_M])
  points, joint_path = points[keep], joint_path[keep]
  return geometry.cumulative_length(points), points, joint_path


def _rotations_about_z(count):
  """(count, 2, 2) rotations of the xy plane, evenly between 0 and 90 degrees (exclusive)."""
  angles = np.arange(1, count + 1) * (0.5 * np.pi / (count + 1))
  cos, sin = np.cos(angles), np.sin(angles)
  return np.stack([np.stack([cos, -sin], -1), np.stack([sin, cos], -1)], 1)


def combined_path(points, joint_path, rotated_boxes=0):
  """The stroke as a `toppra.SplineInterpolator` over its arc length.

  Args:
    points: (N, 3) tip polyline, m.
    joint_path: (N, 6) joint angles at those points, rad.
    rotated_boxes: how many copies of the tip's (x, y), rotated about z,
      to append (see `stroke_profile`).

  Returns:
    (path, s): the path x(s) = [p, s, q, (R_k p_xy)...] of dimension
    10 + 2 rotated_boxes, and the arc length of the samples (its knots), m.
  """
  s, points, joint_path = _arc_length_samples(points, joint_path)
  rotated = [points[:, :2] @ r.T for r in _rotations_about_z(rotated_boxes)]
  waypoints = np.hstack([points, s[:, None], joint_path, *rotated])
  return toppra.SplineInterpolator(s, waypoints), s


def spline_deviation(points):
  """How far the cubic spline through a polyline's samples strays from it.

  Args:
    points: (N, 3) tip polyline, m.

  Returns:
    (distance_max_m, speed_ratio_range, curvature_max_per_m): the largest
    distance of the spline's midpoints between samples from the polyline's
    (m), the range of |dp/ds| (1 for the polyline), and the spline's largest
    curvature |d^2p/ds^2|, 1/m.
  """
  s, points, _ = _arc_length_samples(points, np.zeros((len(points), _NUM_JOINTS)))
  spline = toppra.SplineInterpolator(s, points)
  middle = 0.5 * (s[1:] + s[:-1])
  chord_middle = 0.5 * (points[1:] + points[:-1])
  distance = np.linalg.norm(spline(middle) - chord_middle, axis=1).max()
  dense = np.linspace(s[0], s[-1], 8 * len(s))
  speed = np.linalg.norm(spline(dense, 1), axis=1)
  curvature = np.linalg.norm(spline(s, 2), axis=1).max()
  return float(distance), (float(speed.min()), float(speed.max())), float(curvature)


def stroke_profile(points, joint_path, pen_speed_mps, pen_accel_mps2, joint_speed_radps=None,
                   grid_per_sample=_GRID_PER_SAMPLE, rotated_boxes=0, joint_accel_radps2=None):
  """The time-optimal rest-to-rest motion along one pen-down path, on one grid.

  Why it is a lower bound. The limits the writing profile must keep are the
  pen speed |dp/dt| <= v_max, the pen acceleration |d^2p/dt^2| <= a_max (the
  norm of the tip's acceleration vector, tangential and normal together) and
  the joint speeds |dq_j/dt| <= qd_max. TOPP-RA is given the same pen speed
  limit (on ds/dt, equal to |dp/dt| since s is the tip's arc length) and the
  same joint speed limits, but only a box on the acceleration's components,
  |d^2p_i/dt^2| <= a_max for i = x, y, z. Every acceleration with
  |a| <= a_max has |a_i| <= |a| <= a_max, so every motion allowed by the real
  limits is allowed here too; the fastest motion over this larger set can
  only be faster (or as fast). Its time is therefore a lower bound, valid
  against any profile along these paths that keeps the full acceleration
  vector within a_max. (It is no bound for a profile that limits only the
  tangential acceleration d^2s/dt^2: such a profile may take corners faster.)

  The box lets the tip accelerate at up to sqrt(2) a_max diagonally in the
  plane (sqrt(3) in space). `rotated_boxes` > 0 tightens it, still a valid
  bound: the same box limit on copies of the tip's (x, y) rotated about z
  (by 45 degrees for one copy) holds for every |a| <= a_max too, since a
  rotation keeps the norm, and the boxes together cut the square down to a
  regular polygon (an octagon for one copy: at most 1.082 a_max).

  Discretisation: TOPP-RA keeps the limits at the gridpoints, with constant
  d^2s/dt^2 between them, and its time falls toward the continuous optimum
  as the grid is refined, about halving its excess with each halving of the
  grid on these paths (first order; corners dominate). `stroke_time_lower_bound`
  extrapolates from two grids.

  Args:
    points: (N, 3) pen-tip polyline, m, sampled every ~0.5 mm.
    joint_path: (N, 6) the arm's joint angles at those points, rad.
    pen_speed_mps: v_max, m/s.
    pen_accel_mps2: a_max, m/s^2.
    joint_speed_radps: qd_max, rad/s, a scalar or one per joint; None for no
      joint speed limit.
    grid_per_sample: TOPP-RA gridpoints per sampling interval, evenly
      spaced; the samples (the spline's knots, where its curvature peaks: it
      is linear in s between them) are always gridpoints.
    rotated_boxes: extra acceleration boxes, see above; 0 is the plain box.
    joint_accel_radps2: qdd_max, rad/s^2, on every joint, or None for none
      (the pen-up hops': their joint path must then be smooth, solved at
      every sample, since the spline's second derivative is what is limited).

  Returns:
    A `StrokeProfile`.

  Raises:
    RuntimeError: if TOPP-RA finds no parameterisation.
  """
  if not pen_speed_mps > 0 or not pen_accel_mps2 > 0:
    raise ValueError(f"pen limits must be positive, got {pen_speed_mps}, {pen_accel_mps2}")
  path, knots = combined_path(points, joint_path, rotated_boxes)
  if len(knots) < 2 or knots[-1] < _MIN_LENGTH_M:
    zero = np.zeros(1)
    return StrokeProfile(0.0, zero, zero, zero, 0.0)
  joint_speed = np.broadcast_to(np.inf if joint_speed_radps is None else joint_speed_radps,
                                (_NUM_JOINTS,))
  # toppra takes inf for "no limit" in both constraints (the same times as a
  # large finite limit, to the last digit).
  rotated = np.full(2 * rotated_boxes, 1.0)
  speed_limit = np.concatenate([np.full(3, np.inf), [pen_speed_mps], joint_speed,
                                np.inf * rotated])
  joint_accel = np.inf if joint_accel_radps2 is None else joint_accel_radps2
  accel_limit = np.concatenate([np.full(3, pen_accel_mps2), [np.inf],
                                np.full(_NUM_JOINTS, joint_accel), pen_accel_mps2 * rotated])
  constraints = [toppra_constraint.JointVelocityConstraint(speed_limit),
                 toppra_constraint.JointAccelerationConstraint(accel_limit)]
  fractions = np.arange(grid_per_sample) / grid_per_sample
  gridpoints = np.append((knots[:-1, None] + np.diff(knots)[:, None] * fractions).ravel(),
                         knots[-1])
  instance = toppra_algorithm.TOPPRA(constraints, path, gridpoints=gridpoints,
                                     solver_wrapper="seidel")
  instance.compute_parameterization(0.0, 0.0)
  data = instance.problem_data
  if data.return_code != toppra_algorithm.ParameterizationReturnCode.Ok:
    raise RuntimeError(f"TOPP-RA failed on a {knots[-1] * 1e3:.1f} mm stroke: {data.return_code}")
  sdot = np.maximum(np.asarray(data.sd_vec, dtype=float), 0.0)
  # Constant d^2s/dt^2 between gridpoints: each interval takes 2 ds / (sdot_i + sdot_i+1).
  t = np.concatenate([[0.0], np.cumsum(2.0 * np.diff(gridpoints) / (sdot[1:] + sdot[:-1]))])
  sddot = np.diff(sdot**2) / (2.0 * np.diff(gridpoints))
  tip_accel = (path(gridpoints[:-1], 1)[:, :3] * sddot[:, None] +
               path(gridpoints[:-1], 2)[:, :3] * sdot[:-1, None]**2)
  return StrokeProfile(float(t[-1]), t, gridpoints, sdot,
                       float(np.linalg.norm(tip_accel, axis=1).max()))


def stroke_time_lower_bound(points, joint_path, pen_speed_mps, pen_accel_mps2,
                            joint_speed_radps=None, grid_per_sample=_GRID_PER_SAMPLE,
                            extrapolate=True, rotated_boxes=0, return_profile=False,
                            joint_accel_radps2=None):
  """The minimum time to write one pen-down path from rest to rest, seconds.

  See `stroke_profile` for why this is a lower bound.

  Args:
    points, joint_path, pen_speed_mps, pen_accel_mps2, joint_speed_radps,
      grid_per_sample, rotated_boxes: as for `stroke_profile`.
    extrapolate: solve on `grid_per_sample` and on twice as many gridpoints
      and extrapolate to the continuous limit (Richardson, first order:
      T = T_fine - (T_coarse - T_fine)); at 8 and 16 per sample this agrees
      with the extrapolation from 16 and 32 to 0.05% per stroke. If False,
      the time on `grid_per_sample` alone, which overestimates the
      continuous optimum (by ~0.7% at 8 per sample, ~8% at 1 on text).
    return_profile: also return the `StrokeProfile` of the finest grid.

  Returns:
    The duration in seconds; with `return_profile`, (duration, `StrokeProfile`).
  """
  args = (points, joint_path, pen_speed_mps, pen_accel_mps2, joint_speed_radps)
  profile = stroke_profile(*args, grid_per_sample, rotated_boxes, joint_accel_radps2)
  duration = profile.duration_s
  if extrapolate:
    coarse = duration
    profile = stroke_profile(*args, 2 * grid_per_sample, rotated_boxes, joint_accel_radps2)
    # Never above the finer grid's own time, should the excess not fall.
    duration = profile.duration_s - max(coarse - profile.duration_s, 0.0)
  return (duration, profile) if return_profile else duration


def path_time_lower_bound(strokes, pen_speed_mps, pen_accel_mps2, joint_speed_radps=None,
                          grid_per_sample=_GRID_PER_SAMPLE, extrapolate=True, rotated_boxes=0):
  """The sum of `stroke_time_lower_bound` over (points, joint_path) pairs, seconds."""
  return sum(stroke_time_lower_bound(points, joint_path, pen_speed_mps, pen_accel_mps2,
                                     joint_speed_radps, grid_per_sample, extrapolate,
                                     rotated_boxes)
             for points, joint_path in strokes)


def _ik_indices(points, step_m, tolerance_m):
  """Indices of the samples to solve IK at, both ends included.

  Greedy: from each chosen sample, the next is the farthest one at most
  `step_m` along the polyline whose chord stays within `tolerance_m` of the
  samples in between. Joint angles interpolated linearly between two IK
  solutions move the tip along (nearly) that chord, so the chord test keeps
  the interpolation's tip error near `tolerance_m` on tight curves and at
  corners, where a fixed step would cut across.
  """
  arc = geometry.cumulative_length(points)
  indices, i, last = [0], 0, len(points) - 1
  while i < last:
    j = min(int(np.searchsorted(arc, arc[i] + step_m, side="right")) - 1, last)
    j = max(j, i + 1)
    while j > i + 1:
      chord = points[j] - points[i]
      offsets = points[i + 1:j] - points[i]
      along = offsets @ chord / (chord @ chord)
      if np.linalg.norm(offsets - along[:, None] * chord, axis=1).max() <= tolerance_m:
        break
      j -= 1
    indices.append(j)
    i = j
  return np.array(indices)


def joint_path(kinematics, points, q_init, ik_step_m=_IK_STEP_M, ik_tolerance_m=_IK_TOLERANCE_M):
  """Joint angles along a tip polyline, from IK on a subsample.

  Args:
    kinematics: function q -> (tip_pos, jac_pos, tip_axis, jac_rot), such as
      `PenKinematics.at`.
    points: (N, 3) tip polyline, m.
    q_init: (6,) joint angles to start the first solve from, rad.
    ik_step_m: IK at most this far apart along the polyline, m, each solve
      warm-started from the previous one; joint angles in between are
      interpolated linearly in arc length. None solves at every point.
    ik_tolerance_m: closer together where the chord between two solved
      points strays farther than this from the polyline (curves, corners), m.

  Returns:
    (N, 6) joint angles, rad.
  """
  points = np.asarray(points, dtype=float)
  if ik_step_m is None:
    indices = np.arange(len(points))
  else:
    indices = _ik_indices(points, ik_step_m, ik_tolerance_m)
  solved, q = [], np.asarray(q_init, dtype=float)
  for i in indices:
    q = ik.solve(kinematics, q, points[i], target_axis=_PEN_DOWN_AXIS, rest_pose=ur5e.REST_POSE)
    solved.append(q)
  solved = np.array(solved)
  arc = geometry.cumulative_length(points)
  return np.stack([np.interp(arc, arc[indices], solved[:, j]) for j in range(_NUM_JOINTS)],
                  axis=1)


def plan_joint_paths(task_name, task_kwargs=None, ik_step_m=_IK_STEP_M,
                     ik_tolerance_m=_IK_TOLERANCE_M, return_env=False):
  """The planned pen-down strokes of a task, with the arm's joint angles along them.

  Builds the environment (nothing is simulated), takes its planned pen-down
  polylines and solves IK along each with the pen vertical (as the default
  `pen` writes), stroke after stroke, warm-started from the previous solution
  (from `ur5e.REST_POSE` for the first).

  Args:
    task_name: one of `robowriter_dmc.ALL_TASKS`.
    task_kwargs: the task's keyword arguments, or None for its defaults.
    ik_step_m, ik_tolerance_m: see `joint_path`.
    return_env: also return the environment.

  Returns:
    A list of (points (N, 3) m, joint_path (N, 6) rad) pairs, one per stroke;
    with `return_env`, (that list, env).
  """
  env = robowriter_dmc.load(task_name, task_kwargs=task_kwargs)
  env.reset()
  kinematics = pen_kinematics.PenKinematics(env.physics, env.task.arm.joints,
                                            env.task.pen.tip_site).at
  strokes, q = [], ur5e.REST_POSE
  for points in env.task.plan_polylines():
    joints = joint_path(kinematics, points, q, ik_step_m, ik_tolerance_m)
    strokes.append((points, joints))
    q = joints[-1]
  return (strokes, env) if return_env else strokes


def joint_move_time(q_start, q_end, joint_speed_radps, joint_accel_radps2):
  """The minimum time between two joint poses at rest, every joint under the same limits, s.

  The fastest joint's own bang-coast-bang (or bang-bang, if it never reaches the
  speed limit): no motion is faster, and the straight line in joint space, the
  other joints in step, takes exactly that.
  """
  distance = float(np.abs(np.asarray(q_end) - np.asarray(q_start)).max())
  v, a = joint_speed_radps, joint_accel_radps2
  if distance >= v * v / a:
    return distance / v + v / a
  return 2.0 * np.sqrt(distance / a)


def hop_joint_paths(task, stride=4):
  """The plan's pen-up paths, each (points, joint path), solved at every `stride`-th sample.

  Each path's IK is solved at each kept sample (every 2 mm), warm-started from
  the previous one, with the pen axis the task holds there: a smooth joint path,
  as the joints' acceleration limit needs (see `stroke_profile`).
  """
  kinematics = task.kinematics.at
  rest = episode.rest_pose(task.surface)
  axis_mode = "normal" if task.pen_mode == "brush" else task.pen_mode
  q, paths = rest, []
  for move in task.plan.moves:
    if not isinstance(move, plan_lib.PathMove) or move.pen_down:
      continue
    keep = np.unique(np.append(np.arange(0, len(move.points), stride), len(move.points) - 1))
    points = move.points[keep]
    axes = episode.pen_axes(axis_mode, task.surface, points)
    axes = np.broadcast_to(axes, points.shape)
    joints = []
    for point, axis in zip(points, axes):
      q = ik.solve(kinematics, q, point, target_axis=axis, rest_pose=rest)
      joints.append(q)
    paths.append((points, np.array(joints)))
  return paths


def episode_time_lower_bound(task_name, task_kwargs=None, grid_per_sample=_GRID_PER_SAMPLE):
  """TOPP-RA's bound on the whole episode of a task's plan, under the limits the plan keeps.

  The approach and the return: `joint_move_time` at 0.9 pi rad/s and the
  UR5e's 25 rad/s^2. The strokes: `path_time_lower_bound` under the pen's
  speed and acceleration and the writing's 0.75 pi rad/s per joint. The
  pen-up hops: the same, under the travel speed and acceleration, 0.9 pi rad/s
  and 25 rad/s^2 per joint. Each path from rest to rest, as the plan's are.

  Returns:
    A dict of seconds: approach, pen_down, hops, return, total.
  """
  env = robowriter_dmc.load(task_name, task_kwargs=task_kwargs)
  env.reset()
  task, limits = env.task, lookahead.BlendedTiming()
  first, last = task.plan.moves[0], task.plan.moves[-1]
  accel = ur5e.JOINT_ACCEL_LIMIT_RADPS2
  approach = joint_move_time(first.q_start, first.q_end, episode.JOINT_MOVE_SPEED_RADPS, accel)
  back = joint_move_time(last.q_start, last.q_end, episode.JOINT_MOVE_SPEED_RADPS, accel)
  strokes = plan_joint_paths(task_name, task_kwargs)
  pen_down = path_time_lower_bound(strokes, limits.pen_speed_mps, limits.pen_accel_mps2,
                                   limits.joint_speed_radps, grid_per_sample)
  hops = sum(stroke_time_lower_bound(points, joints, limits.travel_speed_mps,
                                     limits.travel_accel_mps2, limits.travel_joint_speed_radps,
                                     grid_per_sample, joint_accel_radps2=accel)
             for points, joints in hop_joint_paths(task))
  return {"approach": approach, "pen_down": pen_down, "hops": hops, "return": back,
          "total": approach + pen_down + hops + back}


def tip_error_max_m(kinematics, strokes):
  """Largest distance from the tip, at the interpolated joint angles, to its point, m."""
  return max(np.linalg.norm(kinematics(q)[0] - p)
             for points, joints in strokes for p, q in zip(points, joints))


def _planned_pen_down_s(plan):
  """Time the plan spends on its pen-down moves, seconds."""
  return sum(m.duration_s for m in plan.moves if isinstance(m, plan_lib.PathMove) and m.pen_down)


def main():
  print(f"limits: pen speed {_PEN_SPEED_MPS} m/s, pen acceleration {_PEN_ACCEL_MPS2} m/s^2, "
        f"joint speed {_JOINT_SPEED_RADPS:.3f} rad/s; {_GRID_PER_SAMPLE} and "
        f"{2 * _GRID_PER_SAMPLE} gridpoints per sample, extrapolated")
  print("| task | strokes | pen-down m | plan pen-down s (its own limits) | TOPP-RA bound s (box) "
        "| TOPP-RA bound s (octagon) | IK tip error max mm | IK wall s | TOPP-RA wall s (box) |")
  print("|---" * 9 + "|")
  for task_name in _TASKS:
    started = time.perf_counter()
    strokes, env = plan_joint_paths(task_name, return_env=True)
    solved = time.perf_counter()
    bound = path_time_lower_bound(strokes, _PEN_SPEED_MPS, _PEN_ACCEL_MPS2, _JOINT_SPEED_RADPS)
    bounded = time.perf_counter()
    octagon = path_time_lower_bound(strokes, _PEN_SPEED_MPS, _PEN_ACCEL_MPS2, _JOINT_SPEED_RADPS,
                                    rotated_boxes=1)
    kinematics = pen_kinematics.PenKinematics(env.physics, env.task.arm.joints,
                                              env.task.pen.tip_site).at
    length = sum(geometry.polyline_length(points) for points, _ in strokes)
    print(f"| {task_name} | {len(strokes)} | {length:.3f} "
          f"| {_planned_pen_down_s(env.task.plan):.1f} "
          f"| {bound:.2f} | {octagon:.2f} | {tip_error_max_m(kinematics, strokes) * 1e3:.3f} "
          f"| {solved - started:.2f} | {bounded - solved:.2f} |")


if __name__ == "__main__":
  main()
