"""What the simulated pen tip did: a per-step record, and the ink it left.

Ink is honest: a point is inked only where the simulated tip was within
`CONTACT_M` of the surface, whatever the plan said.
"""

import numpy as np

CONTACT_M = 1e-3
_INITIAL_CAPACITY = 4096


class TipRecorder:
  """Grows arrays of per-step samples of the tip and the arm.

  Fields: time (s), tip (m, world), target (m, the planned tip position),
  pen_down (the plan's flag), move (index of the plan's move under way),
  surface_distance (m, signed, pen side positive), pen_axis (unit vector
  from flange to tip), joint_pos (rad), joint_vel (rad/s).
  """

  _WIDTHS = dict(time=1, tip=3, target=3, pen_down=1, move=1, surface_distance=1, pen_axis=3,
                 joint_pos=6, joint_vel=6)

  def __init__(self):
    self.clear()

  def clear(self):
    self._size = 0
    self._capacity = _INITIAL_CAPACITY
    self._data = {k: np.zeros((_INITIAL_CAPACITY, w)) for k, w in self._WIDTHS.items()}
    self._columns = [self._data[k] for k in self._WIDTHS]

  def append(self, time, tip, target, pen_down, move, surface_distance, pen_axis, joint_pos,
             joint_vel):
    """Records one step (the fields above, in that order)."""
    if self._size == self._capacity:
      self._data = {k: np.concatenate([v, np.zeros_like(v)]) for k, v in self._data.items()}
      self._columns = [self._data[k] for k in self._WIDTHS]
      self._capacity *= 2
    row = self._size
    for column, value in zip(self._columns, (time, tip, target, pen_down, move, surface_distance,
                                             pen_axis, joint_pos, joint_vel)):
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


def inked(tip, surface_distance, sheet_bounds, contact_m=CONTACT_M):
  """(N,) whether each tip sample left ink: within `contact_m` of the surface, over the sheet."""
  tip = np.asarray(tip)
  x_min, y_min, x_max, y_max = sheet_bounds
  return ((np.abs(np.asarray(surface_distance)) <= contact_m) &
          (tip[:, 0] >= x_min) & (tip[:, 0] <= x_max) &
          (tip[:, 1] >= y_min) & (tip[:, 1] <= y_max))


def ink_polylines(tip, surface_distance, sheet_bounds, contact_m=CONTACT_M):
  """Splits a tip trace into the runs that touched the sheet.

  Args:
    tip: (N, 3) tip positions in time order.
    surface_distance: (N,) their signed distances to the surface, metres.
    sheet_bounds: (x_min, y_min, x_max, y_max) of the material that takes
      ink (the paper, the spherical cap): the surface's equation holds far
      beyond it, where there is nothing to write on.
    contact_m: largest |distance| that still leaves ink.

  Returns:
    A list of (M, 3) arrays, M >= 1, one per continuous inked run.
  """
  tip = np.asarray(tip)
  touching = inked(tip, surface_distance, sheet_bounds, contact_m)
  edges = np.flatnonzero(np.diff(np.concatenate([[0], touching.astype(int), [0]])))
  return [tip[start:stop] for start, stop in zip(edges[::2], edges[1::2])]
