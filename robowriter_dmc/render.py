"""Pictures of the scene with the ink drawn in.

MuJoCo has no ink, so the inked polylines are added to the rendered scene:
as thin capsules in a picture, as lines in a video. `Renderer` keeps one
camera alive across frames (a fresh camera per frame costs about three times
as much on a CPU renderer). A video's ink is an `InkTrail`: the tip's record
simplified as it grows, each line drawn into the scene once, so a frame's ink
costs about the same after 10 characters as after 500.
"""

from dm_control.mujoco import engine
import mujoco
import numpy as np

from robowriter_dmc import geometry

INK_RGBA = np.array([0.08, 0.1, 0.45, 1.0], dtype=np.float32)
# Drawn wider than a pen line so it shows at the default resolutions.
_INK_WIDTH_M = 0.0025
_INK_LINE_PX = 3
# Lifted off the surface a little so the paper does not hide it.
_INK_LIFT_M = 0.0003
# Room in a renderer's scene for ink.
_MAX_INK_PIECES = 10000
# A video's ink lines stay this close to where the tip was (a 640x480 frame's
# pixel is about 1 mm of paper). A line costs Mesa's CPU renderer about 8 us a
# frame: past the budget the tolerance doubles (500 characters take ~6000).
_TRAIL_TOLERANCE_M = 1e-4
_TRAIL_MAX_LINES = 8000


class InkTrail:
  """The ink of an episode as it is written: simplified lines, brought up to date by `update`.

  Each inked run of the tip becomes a polyline simplified within
  `tolerance_m` as it arrives (`geometry.PolylineSimplifier`); a run that
  starts within the tolerance of where the last one ended starts from that
  end, so the line stays continuous. Finished lines (`committed`) only grow,
  so a renderer draws each once. If a run's end leaves more than `max_lines`,
  the tolerance doubles and the lines are simplified again (`generation`
  counts these): the cost stays bounded for a text of any length.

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
    self._chains = []  # finished runs' simplified vertices, lifted
    self._last_end = None  # where the last run ended (unlifted)
    self._run = None  # the run being written
    self._run_committed = 0  # its vertices whose lines are in `committed`
    self._committed = np.zeros((1024, 2, 3))
    self._count = 0

  def update(self, task):
    """Takes in the tip samples `task` recorded since the last update."""
    tip, inked = task.inked_since(self._step)[:2]
    self._step += len(tip)
    for point, touching in zip(tip, inked):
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

  def open_lines(self):
    """(J, 2, 3) the line still being drawn (J = 0 or 1): it changes every update."""
    if self._run is None or len(self._run.finished()) < 2:
      return np.zeros((0, 2, 3))
    return self._lift(np.array([self._run.vertices[-1], self._run.open_end()]))[None]

  def segments(self):
    """(K + J, 2, 3) every line to draw now."""
    return np.concatenate([self.committed, self.open_lines()])

  def _lift(self, points):
    return points if self._surface is None else points + _INK_LIFT_M * self._surface.normal(points)

  def _start_run(self, point):
    self._run = geometry.PolylineSimplifier(self.tolerance_m)
    self._run_committed = 1
    # Contact that flickers for a step does not break the line.
    if self._last_end is not None and np.linalg.norm(point - self._last_end) <= self.tolerance_m:
      self._run.add(self._last_end)

  def _commit(self, vertices):
    """Adds the lines into `vertices` beyond those already committed."""
    if len(vertices) > self._run_committed:
      new = self._lift(np.array(vertices[self._run_committed - 1:]))
      self._append(np.stack([new[:-1], new[1:]], axis=1))
      self._run_committed = len(vertices)

  def _end_run(self):
    finished = self._run.finished()
    self._commit(list(finished))
    self._chains.append(self._lift(finished))
    self._last_end, self._run = finished[-1], None
    if self._count > self._max_lines:
      self._coarsen()

  def _append(self, lines):
    while self._count + len(lines) > len(self._committed):
      self._committed = np.concatenate([self._committed, np.zeros_like(self._committed)])
    self._committed[self._count:self._count + len(lines)] = lines
    self._count += len(lines)

  def _coarsen(self):
    while self._count > self._max_lines:
      self.tolerance_m *= 2
      self._chains = [geometry.simplify(chain, self.tolerance_m) for chain in self._chains]
      self._count = 0
      for chain in self._chains:
        if len(chain) >= 2:
          self._append(np.stack([chain[:-1], chain[1:]], axis=1))
    self.generation += 1


def draw_lines(scene, first, segments, kind=mujoco.mjtGeom.mjGEOM_LINE, width=_INK_LINE_PX):
  """Writes ink `segments` into a scene's geoms from index `first` on.

  Args:
    scene: an `MjvScene` (a renderer's, or a viewer's user scene).
    first: the first geom index to write.
    segments: (K, 2, 3) start and end points.
    kind: mjGEOM_LINE (`width` in pixels) or mjGEOM_CAPSULE (radius in m).
    width: see `kind`.

  Returns:
    The index after the last geom written (at most `scene.maxgeom`).
  """
  stop = min(first + len(segments), scene.maxgeom)
  scene.ngeom = max(scene.ngeom, stop)  # the bindings expose geoms up to ngeom
  geoms = scene.geoms
  for index, (start, end) in zip(range(first, stop), segments):
    geom = geoms[index]
    mujoco.mjv_initGeom(geom, kind, _ZERO3, _ZERO3, _EYE9, INK_RGBA)
    mujoco.mjv_connector(geom, kind, width, start, end)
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

  def draw(self, scene, first, trail, kind=mujoco.mjtGeom.mjGEOM_LINE, width=_INK_LINE_PX):
    """Brings the scene's ink up to `trail`; returns the geom count (the new `scene.ngeom`)."""
    generation, drawn_first, drawn = self._drawn
    if (generation, drawn_first) != (trail.generation, first):
      drawn = 0
    end = draw_lines(scene, first + drawn, trail.committed[drawn:], kind, width)
    self._drawn = (trail.generation, first, end - first)
    scene.ngeom = draw_lines(scene, end, trail.open_lines(), kind, width)
    return scene.ngeom


class Renderer:
  """Renders frames of one physics from one camera, with ink.

  Args:
    physics: the environment's physics.
    camera: a camera name ("top_down", "overview") or id.
    width, height: image size in pixels.
    max_ink_pieces: room in the scene for ink capsules or lines.
    fast: for video: no shadows, reflections or multisampling, ink as lines.
      On a CPU renderer that is about 5x faster. It renders a copy of the
      model (multisampling is fixed when a model's GL context is made), kept
      in step with `physics` at each frame.
  """

  def __init__(self, physics, camera="top_down", width=640, height=480,
               max_ink_pieces=_MAX_INK_PIECES, fast=False):
    self._source = physics
    self._fast = fast
    if fast:
      physics = physics.copy(share_model=False)
      physics.model.vis.quality.offsamples = 0
    self._physics = physics
    self._ink = np.zeros((0, 2, 3))
    self._drawing = TrailDrawing()
    self._camera = engine.Camera(physics, height=height, width=width, camera_id=camera,
                                 max_geom=physics.model.ngeom + max_ink_pieces + 100,
                                 scene_callback=self._scene_callback)

  def _scene_callback(self, physics, scene):
    kind, width = ((mujoco.mjtGeom.mjGEOM_LINE, _INK_LINE_PX) if self._fast else
                   (mujoco.mjtGeom.mjGEOM_CAPSULE, _INK_WIDTH_M / 2))
    if isinstance(self._ink, InkTrail):
      self._drawing.draw(scene, scene.ngeom, self._ink, kind, width)
    else:
      draw_lines(scene, scene.ngeom, self._ink, kind, width)

  def render(self, ink=None):
    """(height, width, 3) uint8 image.

    Args:
      ink: an `InkTrail`, or (K, 2, 3) segment end points, or None.
    """
    self._ink = np.zeros((0, 2, 3)) if ink is None else ink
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
  renderer = Renderer(env.physics, camera, width, height)
  try:
    return renderer.render(ink.segments())
  finally:
    renderer.close()
