"""The room: floor, the arm's mount, light and the named cameras."""

from dm_control import composer
import numpy as np

# The text reads upright from the robot's side (y grows up the page). The
# top-down camera frames the whole writing area; the overview shows the arm
# at work from the reader's left (the start pose points the arm to the right).
_TOP_DOWN = dict(pos=(0.0, 0.35, 1.15), target=(0.0, 0.35, 0.1), fovy=45)
_OVERVIEW = dict(pos=(-1.1, -0.55, 0.95), target=(0.0, 0.3, 0.12), fovy=45)
# The steel plate the arm's base is bolted to, on the floor: half its side and its height, m.
# The base's model starts at z = 0, so its foot stands in the plate (as in a recess).
_MOUNT_HALF_SIDE_M = 0.13
_MOUNT_HEIGHT_M = 0.01


def camera_axes(pos, target, up=(0.0, 0.0, 1.0)):
  """MJCF camera axes looking from `pos` at `target`."""
  forward = np.subtract(target, pos) / np.linalg.norm(np.subtract(target, pos))
  if abs(np.dot(forward, up)) > 0.999:  # looking straight down: image up is +y
    up = (0.0, 1.0, 0.0)
  x = np.cross(forward, up)
  x /= np.linalg.norm(x)
  return np.concatenate([x, np.cross(x, forward)])


class WritingArena(composer.Arena):
  """A floor, the arm's mount plate, sky, lights and the cameras "top_down" and "overview".

  Neither floor nor mount collides in the physics (nothing in the scene
  does, but a sprung nib); the fault watch collides the arm with them
  (`solids`).
  """

  def _build(self, name="robowriter"):
    super()._build(name=name)
    root = self.mjcf_model
    # The servos' velocity gains are stiff for the light wrist (kv dt / I ~ 2):
    # implicit integration of that damping keeps them stable at 2 ms steps.
    root.option.integrator = "implicitfast"
    root.visual.__getattr__("global").offwidth = 1920
    root.visual.__getattr__("global").offheight = 1080
    root.visual.quality.shadowsize = 4096
    root.asset.add("texture", name="skybox", type="skybox", builtin="gradient",
                   rgb1=(0.85, 0.9, 0.95), rgb2=(0.45, 0.55, 0.65), width=256, height=256)
    grid = root.asset.add("texture", name="floor", type="2d", builtin="checker",
                          rgb1=(0.72, 0.74, 0.76), rgb2=(0.66, 0.68, 0.7), width=512, height=512)
    floor = root.asset.add("material", name="floor", texture=grid, texrepeat=(8, 8),
                           reflectance=0.05)
    self._floor = root.worldbody.add("geom", name="floor", type="plane", size=(3, 3, 0.1),
                                     material=floor, contype=0, conaffinity=0)
    steel = root.asset.add("material", name="mount", rgba=(0.35, 0.36, 0.38, 1),
                           specular=0.3)
    self._mount = root.worldbody.add(
        "geom", name="mount", type="box", material=steel, contype=0, conaffinity=0,
        size=(_MOUNT_HALF_SIDE_M, _MOUNT_HALF_SIDE_M, _MOUNT_HEIGHT_M / 2),
        pos=(0.0, 0.0, _MOUNT_HEIGHT_M / 2))
    root.worldbody.add("light", name="key", pos=(0.5, 1.0, 2.5), dir=(-0.2, -0.4, -1),
                       diffuse=(0.7, 0.7, 0.7), castshadow=True)
    root.worldbody.add("light", name="fill", pos=(-1.0, -0.5, 2.0), dir=(0.4, 0.3, -1),
                       diffuse=(0.3, 0.3, 0.3), castshadow=False)
    for camera_name, view in (("top_down", _TOP_DOWN), ("overview", _OVERVIEW)):
      root.worldbody.add("camera", name=camera_name, pos=view["pos"],
                         xyaxes=camera_axes(view["pos"], view["target"]), fovy=view["fovy"])

  @property
  def solids(self):
    """{what, in words: [its MJCF geoms]} of the room's solid things: the floor and the mount."""
    return {"the floor": [self._floor], "the mount": [self._mount]}
