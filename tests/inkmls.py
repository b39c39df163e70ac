"""Small InkML recordings for the tests: quick to plan and to write."""

import numpy as np

# TWO_LINES's drawn height, m: 3 cm, a few seconds of writing.
TWO_LINES_HEIGHT_M = 0.03


def inkml(traces, channels=("X", "Y", "T", "F")):
  """An InkML document of `traces`, each (N, 4) rows of x mm, y mm (down), t s and force."""
  keep = [("X", "Y", "T", "F").index(c) for c in channels]
  format_ = "".join(f'<channel name="{c}" type="decimal"'
                    + {"X": ' units="mm"', "Y": ' units="mm"', "T": ' units="s"',
                       "F": ' min="0" max="1"'}[c] + "/>" for c in channels)
  body = "".join("<trace>" + ", ".join(" ".join(f"{v:.6g}" for v in np.asarray(row)[keep])
                                       for row in trace) + "</trace>" for trace in traces)
  return (f'<ink xmlns="http://www.w3.org/2003/InkML"><traceFormat>{format_}</traceFormat>'
          f"{body}</ink>")


def _line(y_mm, start_s, force, slow_first):
  """A 20 mm line along x at `y_mm`: its first half at 20 mm/s and its second at 80 (or not)."""
  x = np.linspace(0.0, 20.0, 41)
  speeds = np.where(x[1:] <= 10.0, 20.0, 80.0) if slow_first else np.full(40, 32.0)
  t = start_s + np.concatenate([[0.0], np.cumsum(np.diff(x) / speeds)])
  return np.column_stack([x, np.full_like(x, y_mm), t, np.full_like(x, force)])


# Two lines, 10 mm apart: the upper one written slowly then fast and pressed hard (0.9), the
# lower one at an even pace and pressed lightly (0.1).
TWO_LINES_TRACES = (_line(0.0, 0.0, 0.9, slow_first=True),
                    _line(10.0, 1.5, 0.1, slow_first=False))
TWO_LINES = inkml(TWO_LINES_TRACES)
