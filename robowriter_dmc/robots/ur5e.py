"""The UR5e's numbers: its joints, the course brief's poses, and its joint speed limit.

Every floor reads them from here: the planner (the approach and the return),
the controller's action bound, the grader's checks and the joint plots. The
arm's model itself is `xml/ur5e.xml`, built into an entity by
`entities.ur5e`.
"""

import numpy as np

# The joints, base to flange, as the MJCF names them.
JOINT_NAMES = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
# The course brief's start and end pose, rad.
START_POSE = np.array([0.0, -2.32, -1.38, -2.45, 1.57, 0.0])
# The course brief's rest pose, rad: elbow up, wrist down, pen over the
# writing area. The IK's posture task pulls toward it.
REST_POSE = np.array([-1.57, -1.57, 1.57, -1.57, -1.57, 0.0])
# The rest pose for a pen held level, pointing away from the base along +y (a standing mug's
# side, written from the arm): the wrist turned up a quarter turn. From REST_POSE the IK folds
# the wrist under the desk and sweeps it through the mug on the way.
LEVEL_REST_POSE = np.array([-1.57, -1.57, 1.57, 0.0, 1.57, 0.0])
# The UR5e's joint speed limit (every joint), rad/s.
JOINT_SPEED_LIMIT_RADPS = np.pi
# The joint acceleration every plan keeps to (every joint), rad/s^2.
JOINT_ACCEL_LIMIT_RADPS2 = 25.0

# Constants: a caller that changes its copy in place must not change everyone's.
for _pose in (START_POSE, REST_POSE):
  _pose.flags.writeable = False
# How far from vertical a pen held along a surface's normal may lean where it writes, degrees.
# Over a 4 cm bottle lying across the desk the arm follows the normal to 32 degrees either side
# of the top ("Hi 42" 40 mm tall, every check passed) and folds into itself at 42 (the shoulder
# hits the wrist): a bottle's label is as wide as this lets such a pen write.
MAX_PEN_TILT_DEG = 35.0
