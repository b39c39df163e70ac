"""What the task takes and gives back each step: the action (its spec and its check) and the reward.

Reward, every step: 1 while the tip is within 1 mm of the plan's target,
then a Gaussian tail, 0.1 at 6 mm (`dm_control.utils.rewards.tolerance`'s
shape, bounds 1 mm, margin 5 mm).
"""

import math

from dm_env import specs
import numpy as np

from robowriter_dmc.robots import ur5e

# Built-in mode's action: a bounded offset added to the controller's joint targets.
ACTION_OFFSET_LIMIT_RAD = 0.05
# Reward: 1 while the tip is within 1 mm of its target, fading out over 5 mm
# (a Gaussian that is 0.1 at the margin, as `rewards.tolerance` has it).
_REWARD_BOUND_M = 1e-3
_REWARD_MARGIN_M = 5e-3
_REWARD_SCALE = math.sqrt(-2.0 * math.log(0.1))
# "Follow the plan": six zeros that cannot be changed, so `checked` takes them as they are
# (the runner's zero actions; a policy's own zeros are checked like any action).
ZEROS = np.zeros(6)
ZEROS.flags.writeable = False
_ZERO_BYTES = ZEROS.tobytes()
_FLOAT64 = ZEROS.dtype


def tracking_reward(distance_m):
  """The reward for a tip `distance_m` from its target: 1 within 1 mm, then a Gaussian tail.

  `rewards.tolerance(d, bounds=(0, 1 mm), margin=5 mm)` (its Gaussian, 0.1
  at the margin), in plain floats: it runs every step.
  """
  excess = distance_m - _REWARD_BOUND_M
  if excess <= 0.0:
    return 1.0
  return math.exp(-0.5 * (excess / _REWARD_MARGIN_M * _REWARD_SCALE)**2)


def action_spec(external, joint_names):
  """Six bounded numbers, one per joint, the names tab-separated in the spec's name.

  Built-in mode (`external` False): offsets, rad, within +-0.05; external:
  joint velocities, rad/s, within +-pi.
  """
  limit = ur5e.JOINT_SPEED_LIMIT_RADPS if external else ACTION_OFFSET_LIMIT_RAD
  return specs.BoundedArray((6,), np.float64, minimum=np.full(6, -limit),
                            maximum=np.full(6, limit), name="\t".join(joint_names))


def checked(action, spec):
  """The action as (6,) float64 within `spec` (clipped), or a ValueError saying what is wrong.

  Six zeros (+0.0, the common case: `np.zeros(6)`, "follow the plan") come
  back as `ZEROS`, which the task need not add: x + 0.0 is x but for a
  -0.0, which a servo target never is (a joint angle is a sum, and a sum
  is -0.0 only of two -0.0).
  """
  if action is ZEROS:
    return action
  if isinstance(action, np.ndarray) and action.dtype is _FLOAT64 and action.shape == (6,):
    if action.tobytes() == _ZERO_BYTES:  # one comparison of 48 bytes: cheaper than counting
      return ZEROS
    if not np.count_nonzero(action):  # zeros with a -0.0: finite and within any bounds
      return action
    array = action
  else:
    array = np.asarray(action)
    if array.dtype.kind not in "iuf":
      raise ValueError(f"the action must be {spec.shape[0]} real numbers (one per joint: "
                       f"{spec.name.replace(chr(9), ', ')}), got {action!r}")
    if array.shape != spec.shape:
      raise ValueError(f"the action must have shape {spec.shape} (one number per joint), "
                       f"got shape {array.shape}")
    array = array.astype(np.float64)
  if not np.isfinite(array).all():
    bad = [n for n, v in zip(spec.name.split("\t"), array) if not np.isfinite(v)]
    raise ValueError(f"the action must be finite; got {array.tolist()} (not finite for {bad})")
  return np.clip(array, spec.minimum, spec.maximum)
