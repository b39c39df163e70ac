"""The joint curves of a run: angles, speeds and accelerations against time, with the limits.

The course brief's Figure 12, readable: one row each for the angles, the
speeds (the UR5e's pi rad/s limit drawn) and the accelerations (the 25 rad/s^2
every plan keeps to drawn), the six joints in the same colours, the pen-down
spans shaded.
"""

import os

from matplotlib import figure as figure_lib
import numpy as np

from robowriter_dmc.planning import geometry
from robowriter_dmc.rendering import files
from robowriter_dmc.robots import ur5e


def plot(task, path, title=None):
  """Draws the joint curves of the task's recorded episode to `path` (PNG), whole or not at all."""
  record = task.tip_record()
  t, q, dq = record["time"], record["joint_pos"], record["joint_vel"]
  accel = np.gradient(dq, t, axis=0) if len(t) > 1 else np.zeros_like(dq)
  down = record["pen_down"] > 0.5
  # A bare Figure, not pyplot: drawing a file must not change a notebook's backend.
  figure = figure_lib.Figure(figsize=(10, 7.5), dpi=110)
  axes = figure.subplots(3, 1, sharex=True)
  rows = ((q, "angle (rad)"), (dq, "speed (rad/s)"), (accel, "acceleration (rad/s$^2$)"))
  for ax, (values, label) in zip(axes, rows):
    for start, stop in geometry.runs(down):
      ax.axvspan(t[start], t[stop - 1], color="0.92", lw=0)
    for j, name in enumerate(ur5e.JOINT_NAMES):
      ax.plot(t, values[:, j], lw=1.1, label=name)
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
  for sign in (1, -1):
    axes[1].axhline(sign * ur5e.JOINT_SPEED_LIMIT_RADPS, color="C3", ls="--", lw=1)
    axes[2].axhline(sign * ur5e.JOINT_ACCEL_LIMIT_RADPS2, color="C3", ls="--", lw=1)
  axes[1].text(t[0] if len(t) else 0, ur5e.JOINT_SPEED_LIMIT_RADPS, " UR5e limit, pi rad/s",
               color="C3", va="bottom", fontsize=8)
  axes[2].text(t[0] if len(t) else 0, ur5e.JOINT_ACCEL_LIMIT_RADPS2,
               f" limit, {ur5e.JOINT_ACCEL_LIMIT_RADPS2:g} rad/s$^2$", color="C3",
               va="bottom", fontsize=8)
  axes[0].legend(ncol=6, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 1.25))
  axes[-1].set_xlabel("time (s); shaded: pen down")
  figure.suptitle(title or "joint angles, speeds and accelerations", y=0.995)
  figure.tight_layout()
  with files.atomic_path(path) as temporary:
    figure.savefig(temporary, format=os.path.splitext(path)[1][1:] or "png")
