"""The sprung nib in contact: its force and travel read from MuJoCo, and the depth it is pressed to.

In the contact mode the plan still places the unpressed nib's end (the pen's
`tip` site) on the planned surface; `NibContact.press` moves that target
along the surface normal by the depth `force.NormalForceController` asks
for. The depth fades in over the last `_FADE_M` of each descent (which is
straight down), and when a stroke ends it is let go within `_RELEASE_S`, so
the nib leaves the paper before the hop turns sideways.
"""

import mujoco
import numpy as np

from robowriter_dmc import plan as plan_lib
from robowriter_dmc.entities import pen as pen_lib
from robowriter_dmc.physical import force as force_lib

# The depth fades in over this height above the surface, m.
_FADE_M = 0.01
# ... and is let go over this time when a stroke ends, s (a smoothstep).
_RELEASE_S = 0.02


class NibContact:
  """Reads the nib's contact and presses the plan's targets to hold the force.

  Args:
    physics: the environment's physics.
    pen: the `entities.pen.Pen` (sprung).
    surface: the planned `Surface` (the normal and the height come from it).
    setpoint_n: the pen force to hold while writing, N.
    step_s: the control step, s.
  """

  def __init__(self, physics, pen, surface, setpoint_n, step_s):
    self._model, self._data = physics.model.ptr, physics.data.ptr
    self._nib_geom = int(physics.bind(pen.nib_geom).element_id)
    self._nib_qpos = int(physics.bind(pen.nib_joint).qposadr)
    self.nib_site_id = int(physics.bind(pen.nib_tip_site).element_id)
    self._surface = surface
    self._force = force_lib.NormalForceController(setpoint_n, pen_lib.NIB_STIFFNESS_NPM, step_s)
    self._wrench = np.zeros(6)
    self._step_s = step_s
    self.reset()

  def reset(self):
    self._force.reset()
    self.force_n = 0.0
    self._was_down = False
    self._released_s = None  # time since the stroke ended, while letting go

  @property
  def correction_m(self):
    """How far past the planned surface the controller has found the real one, m."""
    return self._force.correction_m

  def read(self):
    """Measures this step's contact: sets and returns `force_n`, the normal force on the nib, N."""
    data, total = self._data, 0.0
    for i in range(data.ncon):
      geoms = data.contact.geom[i]
      if geoms[0] == self._nib_geom or geoms[1] == self._nib_geom:
        mujoco.mj_contactForce(self._model, data, i, self._wrench)
        total += self._wrench[0]
    self.force_n = total
    return total

  @property
  def travel_m(self):
    """How far the nib is pushed in, m."""
    return float(self._data.qpos[self._nib_qpos])

  def press(self, sample):
    """The plan's `sample` with its Cartesian target pressed along the normal; joint moves as planned."""
    if sample.tip_pos is None:
      return sample
    depth = self._force.depth(self.force_n, sample.pen_down)
    height = float(self._surface.signed_distance(sample.tip_pos))
    weight = min(1.0, max(0.0, 1.0 - height / _FADE_M))
    if self._was_down and not sample.pen_down:
      self._released_s = 0.0
    self._was_down = sample.pen_down
    if self._released_s is not None:
      if height > _FADE_M:  # clear of the surface: the next descent fades in again
        self._released_s = None
      else:
        self._released_s += self._step_s
        u = min(1.0, self._released_s / _RELEASE_S)
        weight *= 1.0 - u * u * (3.0 - 2.0 * u)
    if weight == 0.0:
      return sample
    normal = self._surface.normal(sample.tip_pos)[0]
    return plan_lib.PlanSample(pen_down=sample.pen_down,
                               tip_pos=sample.tip_pos - (weight * depth) * normal,
                               tip_vel=sample.tip_vel)
