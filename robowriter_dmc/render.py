"""Pictures of the scene with the ink drawn in.

MuJoCo has no ink, so the inked polylines are added to the rendered scene as
thin capsules. `Renderer` keeps one camera alive across frames (a fresh
camera per frame costs about three times as much on a CPU renderer).
"""

from dm_control.mujoco import engine
import mujoco
import numpy as np

from robowriter_dmc import geometry

INK_RGBA = np.array([0.08, 0.1, 0.45, 1.0], dtype=np.float32)
# Drawn wider than a pen line so it shows at the default resolutions.
_INK_WIDTH_M = 0.0025
_INK_LINE_PX = 3
# Ink pieces are about this long: enough for smooth curves on screen.
_INK_PIECE_M = 0.001
# Lifted off the surface a little so the paper does not hide it.
_INK_LIFT_M = 0.0003
_MAX_INK_PIECES = 60000


def ink_segments(polylines, surface=None, piece_m=_INK_PIECE_M):
  """(K, 2, 3) start and end points of the capsules that draw the ink.

  Args:
    polylines: the inked polylines, (N, 3) arrays.
    surface: lifts the ink along its normal if given, so it is not hidden.
    piece_m: length of a piece; raised if the ink would need too many.
  """
  polylines = [p for p in polylines if len(p) >= 2]
  total = sum(geometry.polyline_length(p) for p in polylines)
  piece_m = max(piece_m, total / _MAX_INK_PIECES)
  pieces = []
  for polyline in polylines:
    points = geometry.resample(polyline, piece_m)
    if surface is not None:
      points = points + _INK_LIFT_M * surface.normal(points)
    pieces.append(np.stack([points[:-1], points[1:]], axis=1))
  return np.concatenate(pieces) if pieces else np.zeros((0, 2, 3))


def _add_ink(scene, segments, rgba, kind, width):
  for start, end in segments:
    if scene.ngeom >= scene.maxgeom:
      return
    scene.ngeom += 1  # the bindings expose geoms up to ngeom only
    geom = scene.geoms[scene.ngeom - 1]
    mujoco.mjv_initGeom(geom, kind, np.zeros(3), np.zeros(3), np.eye(3).ravel(), rgba)
    mujoco.mjv_connector(geom, kind, width, start, end)


class Renderer:
  """Renders frames of one physics from one camera, with ink.

  Args:
    physics: the environment's physics.
    camera: a camera name ("top_down", "overview") or id.
    width, height: image size in pixels.
    max_ink_pieces: room in the scene for ink capsules.
    fast: for video: no shadows or reflections, ink as lines. On a CPU
      renderer that is about 3x faster (shadows cost the most).
  """

  def __init__(self, physics, camera="top_down", width=640, height=480,
               max_ink_pieces=_MAX_INK_PIECES, fast=False):
    self._segments = np.zeros((0, 2, 3))
    self._fast = fast
    self._camera = engine.Camera(physics, height=height, width=width, camera_id=camera,
                                 max_geom=physics.model.ngeom + max_ink_pieces + 100,
                                 scene_callback=self._scene_callback)

  def _scene_callback(self, physics, scene):
    if self._fast:
      _add_ink(scene, self._segments, INK_RGBA, mujoco.mjtGeom.mjGEOM_LINE, _INK_LINE_PX)
    else:
      _add_ink(scene, self._segments, INK_RGBA, mujoco.mjtGeom.mjGEOM_CAPSULE, _INK_WIDTH_M / 2)

  def render(self, ink_segments_=None):
    """(height, width, 3) uint8 image; `ink_segments_` from `ink_segments`."""
    self._segments = np.zeros((0, 2, 3)) if ink_segments_ is None else ink_segments_
    flags = {"shadow": False, "reflection": False} if self._fast else None
    return self._camera.render(render_flag_overrides=flags)

  def close(self):
    self._camera._scene.free()  # pylint: disable=protected-access


def render_task(env, camera="top_down", width=640, height=480):
  """One frame of a writing environment now, with the ink written so far."""
  renderer = Renderer(env.physics, camera, width, height)
  try:
    return renderer.render(ink_segments(env.task.ink_polylines(), env.task.surface))
  finally:
    renderer.close()
