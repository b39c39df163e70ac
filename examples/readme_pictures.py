"""Writes the README's pictures to docs/images/: each task run to its end.

    .venv/bin/python examples/readme_pictures.py [NAME ...]

NAMEs (e.g. plane_text_long_mixed) limit the run to those pictures.
"""

import os
import sys
import tempfile

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.grading import report
from robowriter_dmc.planning.surfaces import shapes
from robowriter_dmc.rendering import files
from robowriter_dmc.rendering import paper
from robowriter_dmc.rendering import render

_OUT = os.path.join(os.path.dirname(__file__), os.pardir, "docs", "images")
LONG_MIXED_TEXT = ("RoboWriter 机器人写字: Li Ang 李昂, Yang Tiancheng 杨天成 and Wu Zijie 吴梓杰 "
                   "wrote this with a UR5e in 2026. 你好世界! Hello World!")
_LONG = {"text": LONG_MIXED_TEXT, "wrap": True, "time_limit": 1800.0}
# A class's names in the scripts docs/fonts.md describes: marks above, below, stacked, beside.
NAMES_TEXT = ("Zoë Lǐ Áng José Müller Łukasz\nNguyễn Thị Ánh Ελένη Дмитрий\n"
              "Søren Çağla Ďurovičová Guðrún Groß")
_NAMES = {"text": NAMES_TEXT, "time_limit": 600.0}
_CASES = (("plane_name", {}, ""), ("plane_text", {}, ""), ("sphere_name", {}, ""),
          ("sphere_text", {}, ""), ("sphere_text", {"convex": True}, "_convex"),
          ("plane_text", _LONG, "_long_mixed"), ("sphere_text", _LONG, "_long_mixed"),
          ("plane_text", _NAMES, "_names"), ("sphere_drawing", {}, ""),
          ("plane_text", {"surface": "cylinder"}, "_bottle"),
          ("plane_text", {"surface": "cylinder", "axis": "z", "wrap": True}, "_mug"),
          ("plane_text", {"surface": "cylinder", "convex": False}, "_trough"),
          ("plane_text", {"surface": "mesh", "mesh": "car_panel.stl"}, "_car_panel"),
          ("plane_text", {"surface": "mesh", "mesh": "vase.stl", "project_along": (0, 1, 0),
                          "wrap": True}, "_vase"))


def main():
  only = set(sys.argv[1:])
  with tempfile.TemporaryDirectory(prefix="robowriter-meshes-") as meshes:
    # The meshes as a student would bring them: files.
    shapes.car_panel().export(os.path.join(meshes, "car_panel.stl"))
    shapes.vase().export(os.path.join(meshes, "vase.stl"))
    for task_name, kwargs, suffix in _CASES:
      if not only or task_name + suffix in only:
        _picture(task_name, kwargs, suffix, meshes)


def _picture(task_name, kwargs, suffix, meshes):
  """Writes one case's pictures and prints its figures."""
  if "mesh" in kwargs:
    kwargs = dict(kwargs, mesh=os.path.join(meshes, kwargs["mesh"]))
  env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  wall = runner.run_episode(env).wall_s
  stem = os.path.join(_OUT, task_name + suffix)
  files.save_image(render.render_task(env, "overview", 800, 600), stem + "_overview.png")
  files.save_image(render.render_task(env, "top_down", 800, 600), stem + "_top_down.png")
  model = env.physics.model
  for camera in (model.id2name(i, "camera") for i in range(model.ncam)):
    if camera.endswith("/close_up"):  # a prop's own: the bottle's or the mesh's label
      files.save_image(render.render_task(env, camera, 800, 600), stem + "_close_up.png")
  paper.plot(env.task, stem + "_paper.png")
  figures = report.evaluate(env.task, wall)
  print(f"{os.path.basename(stem)}: {figures.simulated_time_s:.1f} s simulated, "
        f"{wall:.1f} s wall, surface error max {figures.pen_down_surface_error_max_mm:.3f} mm")


if __name__ == "__main__":
  main()
