"""Pictures of the scene with the ink drawn in.

MuJoCo has no ink, so the inked polylines are added to the rendered scene at
the ink's widths: as capsules in a picture, as lines in a video (an
`InkStyle` says how wide a geom is drawn for a width). `Renderer` keeps one
camera alive across frames (a fresh camera per frame costs about three times
as much on a CPU renderer). A video's ink is an `InkTrail`: the tip's record
simplified as it grows, each line drawn into the scene once, so a frame's ink
costs about the same after 10 characters as after 500.
"""

import typing

from dm_control.mujoco import engine
import mujoco
import numpy as np

from robowriter_dmc import geometry
from robowriter_dmc.physical import brush

INK_RGBA = np.array([0.08, 0.1, 0.45, 1.0], dtype=np.float32)
# Pictures draw ink at least this wide, so a pen's 0.5 mm line shows at the
# default resolutions; video frames at least 2 px (a 640x480 top-down frame's
# pixel is 1.8 mm of paper). A moving camera's lines are 3 px.
_INK_WIDTH_M = 0.0025
_INK_LINE_MIN_PX = 2
_INK_LINE_PX = 3
# Lifted off the surface a little so the paper does not hide it.
_INK_LIFT_M = 0.0003
# Room in a renderer's scene for ink.
_MAX_INK_PIECES = 10000
# A video's ink lines stay this close to where the tip was (a 640x480 top-down
# frame's pixel is 1.8 mm of paper). A line costs Mesa's CPU renderer about 8 us a
# frame: past the budget the tolerance doubles (500 characters take ~6000).
_TRAIL_TOLERANCE_M = 1e-4
_TRAIL_MAX_LINES = 8000
# The trail simplifies (x, y, z, width * _WIDTH_SCALE): a line's width stays
# within 0.25 mm of its samples' for 0.1 mm of position.
_WIDTH_SCALE = 0.4


class InkTrail:
  """The ink of an episode as it is written: simplified lines with widths, kept up to date.

  Each inked run of the tip becomes a polyline simplified within
  `tolerance_m` as it arrives, its width carried along as a fourth
  coordinate (`_InkRun`): each line keeps its samples within `tolerance_m`
  of it and their widths within about `width_tolerance_m` of its width. A
  run that starts within the tolerance of where the last one ended starts
  from that end, so the line stays continuous. Finished lines (`committed`,
  `committed_widths`) only grow, so a renderer draws each once. If a run's
  end leaves more than `max_lines`, the tolerance doubles and the lines are
  simplified again (`generation` counts these): the cost stays bounded for
  a text of any length.

  Args:
    surface: lifts the lines along its normal so the surface does not hide them.
    tolerance_m: largest distance of the drawn line from the recorded tip, m.
    max_lines: most lines to hold.
  """

  def __init__(self, surface=None, tolerance_m=_TRAIL_TOLERANCE_M, max_lines=_TRAIL_MAX_LINES):
    self._surface = surface
    self.tolerance_m = tolerance_m
    self._max_lines = max_lines
    self.generation = 0
    self._step = 0
    self._chains = []  # finished runs' simplified (x, y, z, scaled width) vertices, lifted
    self._last_end = None  # where the last run ended (unlifted, with its scaled width)
    self._run = None  # the run being written
    self._run_committed = 0  # its vertices whose lines are in `committed`
    self._committed = np.zeros((1024, 2, 3))
    self._widths = np.zeros(1024)
    self._count = 0

  @property
  def width_tolerance_m(self):
    """How far a sample's ink width may be from the interpolated width of its line, m."""
    return self.tolerance_m / _WIDTH_SCALE

  def update(self, task):
    """Takes in the tip samples and ink widths `task` recorded since the last update."""
    tip, inked, width = task.inked_since(self._step)
    self._step += len(tip)
    points = np.hstack([tip, _WIDTH_SCALE * np.asarray(width, float)[:, None]])
    for point, touching in zip(points, inked):
      if touching:
        if self._run is None:
          self._start_run(point)
        self._run.add(point)
        self._commit(self._run.vertices)
      elif self._run is not None:
        self._end_run()

  @property
  def committed(self):
    """(K, 2, 3) the finished lines, in the order written: only grows within a generation."""
    return self._committed[:self._count]

  @property
  def committed_widths(self):
    """(K,) the ink's width along each of `committed`, m."""
    return self._widths[:self._count]

  def open_lines(self):
    """(J, 2, 3) the line still being drawn (J = 0 or 1): it changes every update."""
    return self._open()[0]

  def open_widths(self):
    """(J,) the ink's width along `open_lines()`, m."""
    return self._open()[1]

  def segments(self):
    """(K + J, 2, 3) every line to draw now."""
    return np.concatenate([self.committed, self.open_lines()])

  def widths(self):
    """(K + J,) the ink's width along each of `segments()`, m."""
    return np.concatenate([self.committed_widths, self.open_widths()])

  def _open(self):
    if self._run is None or not self._run.has_open_end():
      return np.zeros((0, 2, 3)), np.zeros(0)
    return _lines(self._lift(np.array([self._run.vertices[-1], self._run.open_end()])))

  def _lift(self, points):
    """(N, 4) vertices moved off the surface along its normal, their widths kept."""
    if self._surface is None:
      return points
    lifted = points.copy()
    lifted[:, :3] += _INK_LIFT_M * self._surface.normal(points[:, :3])
    return lifted

  def _start_run(self, point):
    self._run = _InkRun(self.tolerance_m)
    self._run_committed = 1
    # Contact that flickers for a step does not break the line.
    if (self._last_end is not None and
        np.linalg.norm(point[:3] - self._last_end[:3]) <= self.tolerance_m):
      self._run.add(self._last_end)

  def _commit(self, vertices):
    """Adds the lines into `vertices` beyond those already committed."""
    if len(vertices) > self._run_committed:
      self._append(*_lines(self._lift(np.array(vertices[self._run_committed - 1:]))))
      self._run_committed = len(vertices)

  def _end_run(self):
    finished = self._run.finished()
    self._commit(list(finished))
    self._chains.append(self._lift(finished))
    self._last_end, self._run = finished[-1], None
    if self._count > self._max_lines:
      self._coarsen()

  def _append(self, lines, widths):
    while self._count + len(lines) > len(self._committed):
      self._committed = np.concatenate([self._committed, np.zeros_like(self._committed)])
      self._widths = np.concatenate([self._widths, np.zeros_like(self._widths)])
    self._committed[self._count:self._count + len(lines)] = lines
    self._widths[self._count:self._count + len(lines)] = widths
    self._count += len(lines)

  def _coarsen(self):
    while self._count > self._max_lines:
      self.tolerance_m *= 2
      self._chains = [_InkRun.simplify(chain, self.tolerance_m) for chain in self._chains]
      self._count = 0
      for chain in self._chains:
        if len(chain) >= 2:
          self._append(*_lines(chain))
    self.generation += 1


class _InkRun:
  """One inked run simplified as its samples arrive: vertices (x, y, z, width * _WIDTH_SCALE).

  `geometry.PolylineSimplifier` in four dimensions keeps every sample within
  `tolerance` of the line in space, and of its width interpolated along it
  once scaled. A line is drawn at one width, so a vertex is also made before
  a sample whose scaled width is more than `tolerance` from the anchor's: a
  taper is drawn in steps (a jump between two samples stays one line).
  """

  def __init__(self, tolerance):
    self._tolerance = tolerance
    self._piece = geometry.PolylineSimplifier(tolerance)
    self.vertices = []  # fixed vertices, the last one the anchor: they never move

  @classmethod
  def simplify(cls, points, tolerance):
    """(M, 4) `points` simplified as if they had arrived one by one."""
    run = cls(tolerance)
    for point in points:
      run.add(point)
    return run.finished()

  def add(self, point):
    """Adds the next (4,) sample."""
    if self.has_open_end() and abs(point[3] - self.vertices[-1][3]) > self._tolerance:
      # The newest sample becomes a vertex, and a new piece starts from it.
      newest = self.open_end()
      self._piece = geometry.PolylineSimplifier(self._tolerance)
      self._piece.add(newest)
      self.vertices.append(newest)
    known = len(self._piece.vertices)
    self._piece.add(point)
    self.vertices += self._piece.vertices[known:]

  def open_end(self):
    """The newest sample, where the still growing line ends."""
    return self._piece.open_end()

  def finished(self):
    """(M, 4) the simplified run: the fixed vertices and the newest sample."""
    return np.array(self.vertices + [self.open_end()] if self.has_open_end() else self.vertices)

  def has_open_end(self):
    """Whether a sample is past the anchor (the simplifier hands back the anchor itself if not)."""
    return bool(self.vertices) and self.open_end() is not self.vertices[-1]


def _lines(vertices):
  """(K, 2, 3) the lines between consecutive (N, 4) vertices, and (K,) their widths, m.

  A line's width is the mean of its ends'.
  """
  widths = vertices[:, 3] / _WIDTH_SCALE
  return (np.stack([vertices[:-1, :3], vertices[1:, :3]], axis=1),
          (widths[:-1] + widths[1:]) / 2)


class InkStyle(typing.NamedTuple):
  """How ink becomes scene geoms: their `kind`, and `sizes(segments (K, 2, 3), widths (K,) m)`.

  The sizes, (K,), are radii in m for mjGEOM_CAPSULE, widths in px for mjGEOM_LINE.
  """

  kind: int
  sizes: typing.Callable[[np.ndarray, np.ndarray], np.ndarray]


def capsules(min_width_m=_INK_WIDTH_M):
  """Ink as capsules as wide as it is, but at least `min_width_m` (a picture's style)."""
  return InkStyle(mujoco.mjtGeom.mjGEOM_CAPSULE,
                  lambda segments, widths: np.maximum(widths, min_width_m) / 2)


def fixed_lines(width_px=_INK_LINE_PX):
  """Ink as lines `width_px` wide whatever its width (a moving camera's style)."""
  return InkStyle(mujoco.mjtGeom.mjGEOM_LINE,
                  lambda segments, widths: np.full(len(segments), float(width_px)))


def camera_lines(physics, camera_id, height, min_px=_INK_LINE_MIN_PX):
  """Ink as lines as many pixels wide as it is seen from a fixed camera, but at least `min_px`.

  A line's width is its ink's over a pixel's size at the line's middle, with
  the camera where it is when the line is drawn (Mesa rounds it to whole
  pixels). `camera_id` is the physics' camera's (not -1, the free camera);
  `height` the image's, px.
  """
  focal_px = height / 2 / np.tan(np.radians(physics.model.cam_fovy[camera_id]) / 2)

  def sizes(segments, widths):
    position = physics.data.cam_xpos[camera_id]
    forward = -physics.data.cam_xmat[camera_id].reshape(3, 3)[:, 2]
    # Elementwise, so a line's width is the same drawn alone or with others.
    depth = ((segments.mean(axis=1) - position) * forward).sum(axis=1)
    return np.maximum(widths * focal_px / depth, min_px)

  return InkStyle(mujoco.mjtGeom.mjGEOM_LINE, sizes)


def draw_lines(scene, first, segments, widths=None, style=None):
  """Writes ink `segments` into a scene's geoms from index `first` on.

  Args:
    scene: an `MjvScene` (a renderer's, or a viewer's user scene).
    first: the first geom index to write.
    segments: (K, 2, 3) start and end points.
    widths: (K,) the ink's width along each, m; None for the style's least.
    style: an `InkStyle`: how wide a geom is drawn for a width; by default
      `fixed_lines()`.

  Returns:
    The index after the last geom written (at most `scene.maxgeom`).
  """
  style = style or fixed_lines()
  sizes = style.sizes(segments, np.zeros(len(segments)) if widths is None else widths)
  stop = min(first + len(segments), scene.maxgeom)
  scene.ngeom = max(scene.ngeom, stop)  # the bindings expose geoms up to ngeom
  geoms = scene.geoms
  for index, (start, end), size in zip(range(first, stop), segments, sizes):
    geom = geoms[index]
    mujoco.mjv_initGeom(geom, style.kind, _ZERO3, _ZERO3, _EYE9, INK_RGBA)
    mujoco.mjv_connector(geom, style.kind, size, start, end)
  return stop


_ZERO3, _EYE9 = np.zeros(3), np.eye(3).ravel()


class TrailDrawing:
  """Keeps an `InkTrail` drawn in a scene whose geoms past `first` persist between frames.

  A renderer's scene keeps the geoms past the model's from one frame to the
  next, and so does a viewer's user scene: each `draw` writes only the lines
  committed since the last, then the open line, unless the trail was
  coarsened or the first index moved.
  """

  def __init__(self):
    self._drawn = (None, None, 0)  # (trail generation, first geom, committed lines drawn)

  def draw(self, scene, first, trail, style=None):
    """Brings the scene's ink up to `trail` (an `InkTrail`); returns the new `scene.ngeom`.

    `scene`, `first` and `style` are as for `draw_lines`.
    """
    generation, drawn_first, drawn = self._drawn
    if (generation, drawn_first) != (trail.generation, first):
      drawn = 0
    end = draw_lines(scene, first + drawn, trail.committed[drawn:],
                     trail.committed_widths[drawn:], style)
    self._drawn = (trail.generation, first, end - first)
    scene.ngeom = draw_lines(scene, end, trail.open_lines(), trail.open_widths(), style)
    return scene.ngeom


class Renderer:
  """Renders frames of one physics from one camera, with ink.

  Pictures draw the ink as capsules as wide as it is, at least
  `min_ink_width_m` (2.5 mm by default, so a 0.5 mm ballpoint line shows; a
  brush's pictures pass its 1 mm tip, so thin shows thin); video frames
  (`fast`) as lines as many pixels wide as the ink is seen from the camera,
  at least 2 px.

  Args:
    physics: the environment's physics.
    camera: a camera name ("top_down", "overview") or id.
    width, height: image size in pixels.
    max_ink_pieces: room in the scene for ink capsules or lines.
    fast: for video: no shadows, reflections or multisampling, ink as lines.
      On a CPU renderer that is about 5x faster. It renders a copy of the
      model (multisampling is fixed when a model's GL context is made), kept
      in step with `physics` at each frame.
    min_ink_width_m: a picture's thinnest ink, m.
  """

  def __init__(self, physics, camera="top_down", width=640, height=480,
               max_ink_pieces=_MAX_INK_PIECES, fast=False, min_ink_width_m=_INK_WIDTH_M):
    self._source = physics
    if fast:
      physics = physics.copy(share_model=False)
      physics.model.vis.quality.offsamples = 0
    self._physics = physics
    self._fast = fast
    self._ink = (np.zeros((0, 2, 3)), None)
    self._drawing = TrailDrawing()
    self._camera = engine.Camera(physics, height=height, width=width, camera_id=camera,
                                 max_geom=physics.model.ngeom + max_ink_pieces + 100,
                                 scene_callback=self._scene_callback)
    camera_id = physics.model.name2id(camera, "camera") if isinstance(camera, str) else camera
    if not fast:
      self._style = capsules(min_ink_width_m)
    elif camera_id >= 0:
      self._style = camera_lines(physics, camera_id, height)
    else:  # the free camera moves: a line's pixels would not stay its width
      self._style = fixed_lines()

  def _scene_callback(self, physics, scene):
    if isinstance(self._ink, InkTrail):
      self._drawing.draw(scene, scene.ngeom, self._ink, self._style)
    else:
      draw_lines(scene, scene.ngeom, *self._ink, self._style)

  def render(self, ink=None, widths=None):
    """(height, width, 3) uint8 image.

    Args:
      ink: an `InkTrail`, or (K, 2, 3) segment end points, or None.
      widths: with segments, (K,) the ink's width along each, m; None draws
        them at the least width.
    """
    if ink is None:
      ink = np.zeros((0, 2, 3))
    self._ink = ink if isinstance(ink, InkTrail) else (ink, widths)
    if self._physics is not self._source:
      source, copy = self._source, self._physics
      copy.data.qpos[:] = source.data.qpos
      copy.data.mocap_pos[:] = source.data.mocap_pos
      copy.data.mocap_quat[:] = source.data.mocap_quat
      copy.data.time = source.data.time
      mujoco.mj_kinematics(copy.model.ptr, copy.data.ptr)
      mujoco.mj_comPos(copy.model.ptr, copy.data.ptr)
      mujoco.mj_camlight(copy.model.ptr, copy.data.ptr)
    flags = {"shadow": False, "reflection": False} if self._fast else None
    return self._camera.render(render_flag_overrides=flags)

  def close(self):
    self._camera._scene.free()  # pylint: disable=protected-access
    if self._physics is not self._source:
      self._physics.free()


def render_task(env, camera="top_down", width=640, height=480, ink=None):
  """One picture of a writing environment now, with the ink written so far.

  Args:
    env: a robowriter environment.
    camera, width, height: as for `Renderer`.
    ink: the episode's `InkTrail`, if one is kept up to date; else one is
      made from the whole record. Its simplified lines are drawn as capsules:
      a few hundred for a line of text where 1 mm pieces take thousands.
  """
  if ink is None:
    ink = InkTrail(env.task.surface)
  ink.update(env.task)
  thinnest = brush.WIDTH_TIP_M if env.task.pen_mode == "brush" else _INK_WIDTH_M
  renderer = Renderer(env.physics, camera, width, height, min_ink_width_m=thinnest)
  try:
    return renderer.render(ink.segments(), ink.widths())
  finally:
    renderer.close()
