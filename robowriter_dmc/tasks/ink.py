"""What the simulated pen tip did: a per-step record, and the ink it left.

Ink is honest: the task records, every step, the width of ink the tip left
there (0 for none) from where the simulated tip really was, whatever the
plan said (the writing tool says how: `tools`; without contact, a pen inks
where its tip is within `CONTACT_M` of the sheet's surface). The ink's
polylines and widths are the record's runs of nonzero width (`ink_runs`).
"""

import numpy as np

from robowriter_dmc import geometry

CONTACT_M = 1e-3
# A ballpoint's line, metres.
PEN_LINE_WIDTH_M = 5e-4
_INITIAL_CAPACITY = 4096


class TipRecorder:
  """Grows arrays of per-step samples of the tip and the arm.

  Fields: time (s), tip (m, world), target (m, the planned tip position),
  pen_down (the plan's flag), move (index of the plan's move under way),
  surface_distance (m, signed, pen side positive, to the surface where it
  really is), pen_axis (unit vector from flange to tip), joint_pos (rad),
  joint_vel (rad/s), ink_width (m, the ink left there; 0 for none), press
  (m, how far the pen's tip is pressed in: a brush's depth, a sprung nib's
  travel), pen_force (N, the contact's normal force on the nib; 0 without
  contact).
  """

  _WIDTHS = dict(time=1, tip=3, target=3, pen_down=1, move=1, surface_distance=1, pen_axis=3,
                 joint_pos=6, joint_vel=6, ink_width=1, press=1, pen_force=1)

  def __init__(self):
    self.clear()

  def clear(self):
    self._size = 0
    self._capacity = _INITIAL_CAPACITY
    self._data = {k: np.zeros((_INITIAL_CAPACITY, w)) for k, w in self._WIDTHS.items()}
    self._columns = [self._data[k] for k in self._WIDTHS]

  def append(self, time, tip, target, pen_down, move, surface_distance, pen_axis, joint_pos,
             joint_vel, ink_width=0.0, press=0.0, pen_force=0.0):
    """Records one step (the fields above, in that order)."""
    if self._size == self._capacity:
      self._data = {k: np.concatenate([v, np.zeros_like(v)]) for k, v in self._data.items()}
      self._columns = [self._data[k] for k in self._WIDTHS]
      self._capacity *= 2
    row = self._size
    for column, value in zip(self._columns, (time, tip, target, pen_down, move, surface_distance,
                                             pen_axis, joint_pos, joint_vel, ink_width, press,
                                             pen_force)):
      column[row] = value
    self._size = row + 1

  def __len__(self):
    return self._size

  def since(self, start, *fields):
    """Views (no copy) of the named fields' rows from `start` on; width-1 fields flattened.

    Valid until the next `append`: for reading the newest samples cheaply.
    """
    return tuple(self._data[k][start:self._size, 0] if self._WIDTHS[k] == 1
                 else self._data[k][start:self._size] for k in fields)

  def arrays(self):
    """A dict of the recorded fields, each (steps, width); width-1 fields flattened."""
    return {k: (v[:self._size, 0] if self._WIDTHS[k] == 1 else v[:self._size]).copy()
            for k, v in self._data.items()}


def ink_runs(ink_width):
  """(start, stop) index pairs of the continuous runs of nonzero `ink_width`, in order."""
  return geometry.runs(np.asarray(ink_width) > 0)


def ink_polylines(tip, ink_width):
  """Splits a tip trace into the runs that left ink.

  Args:
    tip: (N, 3) tip positions in time order.
    ink_width: (N,) the ink's width at each, metres; 0 where none.

  Returns:
    A list of (M, 3) arrays, M >= 1, one per continuous inked run.
  """
  tip = np.asarray(tip)
  return [tip[start:stop] for start, stop in ink_runs(ink_width)]
