"""What the simulated pen tip did: a per-step record, and the ink it left.

Ink is honest: the task records, every step, the width of ink the tip left
there (0 for none) from where the simulated tip really was, whatever the
plan said (the writing tool says how: `tools`; without contact, a pen inks
where its tip is within `CONTACT_M` of the sheet's surface). The ink's
polylines and widths are the record's runs of nonzero width (`ink_runs`).
"""

import struct

import numpy as np

from robowriter_dmc.planning import geometry

CONTACT_M = 1e-3
# A ballpoint's line, metres.
PEN_LINE_WIDTH_M = 5e-4
_INITIAL_CAPACITY = 4096
# The recorded fields and their widths, in the order `TipRecorder.append` takes them.
_FIELD_WIDTHS = dict(time=1, tip=3, target=3, pen_down=1, move=1, surface_distance=1,
                     pen_axis=3, joint_pos=6, joint_vel=6, ink_width=1, press=1, pen_force=1)


def _field_columns(widths):
  """Each field's columns in a row (an index for width 1, flattened, else a slice); the width."""
  columns, start = {}, 0
  for name, width in widths.items():
    columns[name] = start if width == 1 else slice(start, start + width)
    start += width
  return columns, start


_COLUMNS, _ROW_WIDTH = _field_columns(_FIELD_WIDTHS)
# One row as C doubles: `append` writes a step's row straight into the table's memory.
_ROW = struct.Struct(f"{_ROW_WIDTH}d")


class TipRecorder:
  """Grows a table of per-step samples of the tip and the arm, a row a step.

  Fields: time (s), tip (m, world), target (m, the planned tip position),
  pen_down (the plan's flag), move (index of the plan's move under way),
  surface_distance (m, signed, pen side positive, to the surface where it
  really is), pen_axis (unit vector from flange to tip), joint_pos (rad),
  joint_vel (rad/s), ink_width (m, the ink left there; 0 for none), press
  (m, how far the pen's tip is pressed in: a brush's depth, a sprung nib's
  travel), pen_force (N, the contact's normal force on the nib; 0 without
  contact).
  """

  def __init__(self):
    self.clear()

  def clear(self):
    self._size = 0
    self._rows = np.zeros((_INITIAL_CAPACITY, _ROW_WIDTH))

  def append(self, time, tip, target, pen_down, move, surface_distance, pen_axis, joint_pos,
             joint_vel, ink_width=0.0, press=0.0, pen_force=0.0):
    """Records one step: the fields above, in that order (the vectors as numpy arrays)."""
    if self._size == len(self._rows):
      self._rows = np.concatenate([self._rows, np.zeros_like(self._rows)])
    # The numbers as numpy would store them from a list (each as a double), without the list's
    # conversion: the table is C-contiguous float64, a row `_ROW.size` bytes.
    _ROW.pack_into(self._rows, self._size * _ROW.size, time, *tip.tolist(), *target.tolist(),
                   pen_down, move, surface_distance, *pen_axis.tolist(), *joint_pos.tolist(),
                   *joint_vel.tolist(), ink_width, press, pen_force)
    self._size += 1

  def __len__(self):
    return self._size

  def since(self, start, *fields):
    """Views (no copy) of the named fields' rows from `start` on; width-1 fields flattened.

    Valid until the next `append`: for reading the newest samples cheaply.
    """
    return tuple(self._rows[start:self._size, _COLUMNS[k]] for k in fields)

  def arrays(self):
    """A dict of the recorded fields, each (steps, width); width-1 fields flattened."""
    return {k: self._rows[:self._size, columns].copy() for k, columns in _COLUMNS.items()}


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
