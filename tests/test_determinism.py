"""Same seed, kwargs and actions: a bit-identical trajectory, in two separate processes."""

import os
import subprocess
import sys

_SCRIPT = """
import hashlib, sys
import numpy as np
import robowriter_dmc
controller, action_seed = sys.argv[1], int(sys.argv[2])
env = robowriter_dmc.load("sphere_text", task_kwargs={"text": "Hi", "random": 3,
                                                      "controller": controller})
spec = env.action_spec()
actions = np.random.RandomState(action_seed).uniform(spec.minimum, spec.maximum, (1500, 6))
if controller == "external":
  actions = actions * 0.05  # a gentle random walk: no fault
timestep = env.reset()
for action in actions:
  timestep = env.step(action)
record = env.task.tip_record()
digest = hashlib.sha256()
for key in sorted(record):
  digest.update(np.ascontiguousarray(record[key]).tobytes())
print(len(record["time"]), digest.hexdigest())
"""


def _trajectory_digest(controller, action_seed=11):
  env = dict(os.environ, PYTHONHASHSEED="random")
  out = subprocess.run([sys.executable, "-c", _SCRIPT, controller, str(action_seed)],
                       capture_output=True,
                       text=True, check=True, env=env)
  return out.stdout.split()


def test_two_processes_step_the_same_trajectory_bit_for_bit():
  for controller in ("builtin", "external"):
    first, second = _trajectory_digest(controller), _trajectory_digest(controller)
    assert first == second and first[0] == "1500"


def test_other_actions_give_another_trajectory():
  # So the equality above says something: the digest follows the actions.
  assert _trajectory_digest("builtin", 12) != _trajectory_digest("builtin", 11)
