"""A recorded hand, as the package holds it: pen-down traces in writing order, SI units."""

import dataclasses

import numpy as np


def _frozen(values, shape, what):
  array = np.array(values, dtype=float)
  if array.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, array.shape)):
    raise ValueError(f"{what} must have shape {shape}, got {array.shape}")
  if not np.all(np.isfinite(array)):
    raise ValueError(f"{what} holds values that are not finite numbers")
  array.setflags(write=False)
  return array


@dataclasses.dataclass(frozen=True, eq=False)
class Trace:
  """One pen-down trace: what the pen wrote between touching the page and lifting.

  Attributes:
    xy_m: (N, 2) points, metres, N >= 1: x to the writer's right and y up the
      page (InkML's Y runs down the page; it is turned here, so the writing
      reads as it did on the tablet).
    time_s: (N,) when each point was recorded, seconds, never decreasing,
      on the document's own clock (not shifted to 0); None without a T
      channel.
    force: (N,) the pen's force, 0 to 1 (see `Recording.force_scale`); None
      without an F channel.
    trace_id: the trace's xml:id, or None.
  """
  xy_m: np.ndarray
  time_s: np.ndarray = None
  force: np.ndarray = None
  trace_id: str = None

  def __post_init__(self):
    xy = _frozen(self.xy_m, (None, 2), "xy_m")
    if not len(xy):
      raise ValueError("a trace needs at least one point")
    object.__setattr__(self, "xy_m", xy)
    if self.time_s is not None:
      time_s = _frozen(self.time_s, (len(xy),), "time_s")
      backwards = np.flatnonzero(np.diff(time_s) < 0)
      if len(backwards):
        i = backwards[0]
        raise ValueError(f"time runs backwards at point {i + 2}: {time_s[i]:.6g} s, then "
                         f"{time_s[i + 1]:.6g} s")
      object.__setattr__(self, "time_s", time_s)
    if self.force is not None:
      force = _frozen(self.force, (len(xy),), "force")
      if not (force.min() >= 0 and force.max() <= 1):
        raise ValueError(f"force runs from {force.min():.6g} to {force.max():.6g}; a normalised "
                         "force lies in 0..1")
      object.__setattr__(self, "force", force)


@dataclasses.dataclass(frozen=True, eq=False)
class Recording:
  """A document's pen-down traces, in the order they were written.

  Attributes:
    traces: the `Trace`s, in document order (a traceGroup's traces where
      the group stands, depth first), which is the writing order.
    channels: the channels of the trace formats the traces were read with,
      in the order first met ("X", "Y", "T", "F", "OTx", ...).
    ignored_channels: those of `channels` the package leaves out (all but
      X, Y, T and F).
    units_declared: whether the document declares X's and Y's unit (units
      or resolution) for every trace; if not, InkML's default millimetres
      were used and the size is nominal.
    force_scale: how F was normalised to 0..1, a key of
      `channels.FORCE_SCALES` (several, joined by ", ", where the traces'
      formats differ), or None if no trace has F.
    pen_up_traces: how many traces of type "penUp" (the pen moving in the
      air) were left out.
    source: what it was read from, in words ("the InkML file 'x.inkml'",
      "an InkML string").
  """
  traces: tuple
  channels: tuple
  ignored_channels: tuple = ()
  units_declared: bool = True
  force_scale: str = None
  pen_up_traces: int = 0
  source: str = "a recording"

  def __post_init__(self):
    object.__setattr__(self, "traces", tuple(self.traces))
    if not self.traces:
      raise ValueError("a recording needs at least one pen-down trace")

  @property
  def has_time(self):
    """Whether every trace has its times (T)."""
    return all(trace.time_s is not None for trace in self.traces)

  @property
  def has_force(self):
    """Whether every trace has its force (F)."""
    return all(trace.force is not None for trace in self.traces)

  @property
  def point_count(self):
    """How many points the traces hold."""
    return sum(len(trace.xy_m) for trace in self.traces)

  def bounds(self):
    """(low, high) corners of the box of every point, metres."""
    points = np.concatenate([trace.xy_m for trace in self.traces])
    return points.min(axis=0), points.max(axis=0)
