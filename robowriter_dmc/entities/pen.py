"""A pen for the flange, from `xml/pen.xml`: axis along the flange z, tip 0.12 m out.

With `sprung=True` the nib rides on a spring along the pen's axis, as in a
plotter's pen holder, and collides with the written surface: pressed
against it, the nib slides in by the force over the spring's stiffness.
The `tip` site stays where the unpressed nib's end is (the point the IK
places); the `nib_tip` site moves with the nib (the point that writes).
"""

import functools

from dm_control import composer
from dm_control import mjcf

from robowriter_dmc.entities import assets

# The sprung nib: the spring's stiffness, its travel, and the nib's damping
# and inertia (light, but heavy enough for the contact to be stiff at 2 ms steps).
NIB_STIFFNESS_NPM = 200.0
NIB_TRAVEL_M = 0.01
_NIB_DAMPING_NSPM = 3.0
_NIB_ARMATURE_KG = 0.01
_NIB_MASS_KG = 0.002
# Contact bits: the nib collides with the surface's material, and nothing else does.
NIB_CONTYPE = 2
# How far past the ball its touch sensor's zone reaches, m: a contact's point
# lies inside the ball, at half the penetration (under a millimetre).
_TOUCH_ZONE_MARGIN_M = 0.002
# A ballpoint's ball rolls: the contact is frictionless (condim 1). With the
# paper's friction (0.2 and more) the soft tangential constraint sets up a
# stick-slip chatter at about 40 Hz that lifts the nib off a quarter of the time.
# A stiff contact (6 ms), its impedance rising from 0.9 at the touch to 0.99 at
# 1 mm in: with 0.99 throughout, a steady force let the penetration creep to
# zero, and the contact dropped out for a step every 36 ms.
CONTACT_SOLREF = (0.006, 1.0)
CONTACT_SOLIMP = (0.9, 0.99, 0.001)
CONTACT_CONDIM = 1


@functools.cache
def barrel_clearance():
  """(radius_m, from_tip_m): the pen's barrel, and how far up the pen from the tip it ends, m.

  Read from `xml/pen.xml` (the kinematic pen's; the sprung pen's barrel ends
  farther from the tip): what must clear a concave surface's walls beside the
  nib.
  """
  root = mjcf.from_path(assets.xml_path("pen.xml"))
  barrel, tip = root.find("geom", "barrel"), root.find("site", "tip")
  return float(barrel.size[0]), float(tip.pos[2] - (barrel.pos[2] + barrel.size[1]))


class Pen(composer.Entity):
  """A pen whose `tip` site is the point that writes (the unpressed nib's end if sprung).

  Args:
    sprung: put the nib on a spring that collides with the surface.
  """

  def _build(self, name="pen", sprung=False):
    self._mjcf_root = mjcf.from_path(assets.xml_path("pen.xml"))
    self._mjcf_root.model = name
    self._tip = self._mjcf_root.find("site", "tip")
    self._nib_tip = self._tip
    self._nib_joint = self._nib_force = None
    self._nib = self._mjcf_root.find("geom", "nib")
    if sprung:
      self._build_sprung_nib()

  def _build_sprung_nib(self):
    pen = self._mjcf_root.find("body", "pen")
    # The barrel ends short of the nib's full travel, so a pressed pen keeps it clear.
    barrel = self._mjcf_root.find("geom", "barrel")
    barrel.size, barrel.pos = (barrel.size[0], 0.0375), (0.0, 0.0, 0.0575)
    nib_body = pen.add("body", name="nib", gravcomp=1)
    nib_body.add("inertial", mass=_NIB_MASS_KG, pos=(0, 0, 0.115), diaginertia=(1e-7,) * 3)
    # qpos > 0: the nib pushed in, toward the flange.
    self._nib_joint = nib_body.add(
        "joint", name="nib_travel", type="slide", axis=(0, 0, -1), range=(0.0, NIB_TRAVEL_M),
        limited=True, stiffness=NIB_STIFFNESS_NPM, springref=0.0, damping=_NIB_DAMPING_NSPM,
        armature=_NIB_ARMATURE_KG)
    old = self._nib
    size, fromto, material = old.size, old.fromto, old.material
    old.remove()
    nib_body.add("geom", name="nib", type="capsule", size=size, fromto=fromto,
                 material=material)
    # The ball that touches: a sphere at the nib's end (a capsule's long box meets more
    # of a heightfield's prisms, and the contact hops between them).
    self._nib = nib_body.add("geom", name="nib_ball", type="sphere", size=size,
                             pos=fromto[3:], contype=NIB_CONTYPE, conaffinity=0,
                             solref=CONTACT_SOLREF, solimp=CONTACT_SOLIMP,
                             condim=CONTACT_CONDIM, group=3)
    self._nib_tip = nib_body.add("site", name="nib_tip", pos=self._tip.pos, size=(0.002,),
                                 rgba=(1, 0, 0, 1), group=5)
    # The force on the ball, as MuJoCo's touch sensor sums it over the contacts in this
    # zone when it solves them (the contacts' own forces, read after a step, belong to
    # the contacts found at its end, not yet solved).
    zone = nib_body.add("site", name="nib_touch_zone", type="sphere", pos=fromto[3:],
                        size=(size[0] + _TOUCH_ZONE_MARGIN_M,), rgba=(1, 0, 0, 0.3), group=5)
    self._nib_force = self._mjcf_root.sensor.add("touch", name="nib_force", site=zone)

  @property
  def mjcf_model(self):
    return self._mjcf_root

  @property
  def tip_site(self):
    """Where the unpressed nib's end is: the point the plan and the IK place."""
    return self._tip

  @property
  def nib_tip_site(self):
    """The nib's end, where it touches: `tip_site` unless the nib is sprung."""
    return self._nib_tip

  @property
  def body_geoms(self):
    """The pen's geoms that must not touch the surface: all but the nib's."""
    return [g for g in self._mjcf_root.find_all("geom")
            if g.name not in ("nib", "nib_ball")]

  @property
  def nib_geom(self):
    """The geom that touches the surface: the nib's ball if sprung, else the (visual) nib."""
    return self._nib

  @property
  def nib_force_sensor(self):
    """The touch sensor of the nib's ball (N, the normal force on it), or None if not sprung."""
    return self._nib_force

  @property
  def nib_joint(self):
    """The nib's slide joint (qpos: how far it is pushed in, m), or None if not sprung."""
    return self._nib_joint
