"""A recorded signature written in brush at its writer's pace, on the plane and on the sphere.

    MUJOCO_GL=egl .venv/bin/python examples/handwriting_pictures.py [--out docs/images]

The li_ang sample (InkML with times and force) runs to its end on
`plane_handwriting` and `sphere_handwriting` with `timing="recorded"` (the
writer's own pace, slowed by one factor K) and `pen="brush"` (the recorded
force sets the depth); a camera above each then looks down at the ink, drawn
at the widths the simulated brush left, as `brush_pictures.close_up` draws
them. `handwriting_brush.png` stacks the two, the plane above the sphere.
"""

import argparse
import math
import os

import brush_pictures  # beside this file: run as a script, examples/ is on the path
import numpy as np

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.planning import handwriting
from robowriter_dmc.rendering import files

# The signature's written height, m: small enough that the brush's 1 to 6 mm show thick and thin.
_HEIGHT_M = 0.1
# Each half of the picture, (width, height) px, and the paper shown around the ink, m.
_PANEL_PX = (1280, 520)
_MARGIN_M = 0.025


def view_of(env, panel_px=_PANEL_PX, margin_m=_MARGIN_M):
  """`brush_pictures.close_up`'s view of the whole ink from above, `margin_m` around it."""
  ink = np.concatenate(env.task.ink_polylines())[:, :2]
  low, high = ink.min(axis=0) - margin_m, ink.max(axis=0) + margin_m
  width_px, height_px = panel_px
  # The camera sees `2 d tan(fovy / 2)` of paper vertically at a distance d.
  seen_height_m = max(high[1] - low[1], (high[0] - low[0]) * height_px / width_px)
  fovy = math.radians(env.physics.model.vis.global_.fovy)
  return panel_px, tuple((low + high) / 2), seen_height_m / 2 / math.tan(fovy / 2)


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--out", default="docs/images", help="the folder for the picture")
  args = parser.parse_args()
  panels = []
  for task_name in ("plane_handwriting", "sphere_handwriting"):
    env = robowriter_dmc.load(task_name, task_kwargs={
        "inkml": str(handwriting.sample_path("li_ang")), "timing": "recorded", "pen": "brush",
        "height": _HEIGHT_M})
    run = runner.run_episode(env)
    widths_mm = np.concatenate(env.task.ink_widths()) * 1e3
    print(f"{task_name}: K = {env.task.replay_time_scale:.2f}, simulated {run.simulated_s:.1f} s; "
          f"ink {widths_mm.min():.1f} to {widths_mm.max():.1f} mm wide "
          f"(median {np.median(widths_mm):.1f} mm)")
    panels.append(brush_pictures.close_up(env, view_of(env)))
  path = os.path.join(args.out, "handwriting_brush.png")
  files.save_image(np.concatenate(panels), path)
  print(f"wrote {path} ({os.path.getsize(path) / 1e3:.0f} kB)")


if __name__ == "__main__":
  main()
