"""Writes the README's pictures to docs/images/: each task run to its end, default content.

    MUJOCO_GL=egl .venv/bin/python examples/readme_pictures.py
"""

import os

import robowriter_dmc
from robowriter_dmc import cli
from robowriter_dmc import export
from robowriter_dmc import render
from robowriter_dmc import report

_OUT = os.path.join(os.path.dirname(__file__), os.pardir, "docs", "images")
_CASES = (("plane_name", {}), ("plane_text", {}), ("sphere_name", {}), ("sphere_text", {}),
          ("sphere_text", {"convex": True}))


def main():
  for task_name, kwargs in _CASES:
    env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
    wall = cli.run_episode(env, progress=False)
    stem = os.path.join(_OUT, task_name + ("_convex" if kwargs.get("convex") else ""))
    export.save_image(render.render_task(env, "overview", 800, 600), stem + "_overview.png")
    export.save_image(render.render_task(env, "top_down", 800, 600), stem + "_top_down.png")
    export.plot_paper(env.task, stem + "_paper.png")
    figures = report.evaluate(env.task, wall)
    print(f"{os.path.basename(stem)}: {figures['simulated_time_s']:.1f} s simulated, "
          f"{wall:.1f} s wall, surface error max {figures['pen_down_surface_error_max_mm']:.3f} mm")


if __name__ == "__main__":
  main()
