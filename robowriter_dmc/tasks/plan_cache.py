"""Plans kept by what makes them: a task loaded again with the same options plans nothing.

Planning is most of a task's load (about 1 of its 1.5 s: the arm walked along
every stroke for its joint-speed caps), and the same task is often loaded
again in one process: a notebook's next cell, a viewer's restart, dm_control's
`suite_test` (two loads per determinism check). A plan depends only on the
layout's strokes, the surface, the pen's axis mode, the timing and the arm
and pen's kinematics, so those are its key: the strokes by their numbers, the
kinematics by the compiled model's bytes. A document changed on disk
changes its strokes, and so its key.

A kept plan is shared by every task that asks for it: its arrays are made
read-only, so no task can change another's.
"""

import collections
import hashlib

import mujoco
import numpy as np

MAX_PLANS = 8  # the most kept at once, the least recently asked for dropped: a few MB each
_plans = collections.OrderedDict()


def model_digest(model):
  """The SHA-256 of a compiled `mujoco.MjModel`'s bytes (about 2 ms): its kinematics' key."""
  buffer = np.empty(mujoco.mj_sizeModel(model), np.uint8)
  mujoco.mj_saveModel(model, None, buffer)
  return hashlib.sha256(buffer).hexdigest()


def strokes_digest(layout):
  """The SHA-256 of a `layout.Layout`'s strokes: every number the planner reads."""
  digest = hashlib.sha256()
  for stroke in layout.strokes:
    digest.update(b"stroke")
    for segment in stroke.segments:
      digest.update(np.ascontiguousarray(segment, dtype=float).tobytes() + b"|")
    for channel in (stroke.time_s, stroke.force):
      digest.update(b"-" if channel is None else
                    np.ascontiguousarray(channel, dtype=float).tobytes())
  return digest.hexdigest()


def planned(key, make):
  """The plan kept for `key` (hashable), or `make()`'s, kept for the next time.

  Args:
    key: everything the plan depends on.
    make: function () -> `plan.Plan`.
  """
  if key in _plans:
    _plans.move_to_end(key)
    return _plans[key]
  plan = make()
  for move in plan.moves:
    for value in vars(move).values():
      if isinstance(value, np.ndarray):
        value.flags.writeable = False
  _plans[key] = plan
  while len(_plans) > MAX_PLANS:
    _plans.popitem(last=False)
  return plan


def clear():
  """Forgets every kept plan."""
  _plans.clear()
