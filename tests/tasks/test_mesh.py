"""Text on any triangle mesh (surface="mesh"): a car's panel from above, a vase from the arm."""

import os
import tempfile

import numpy as np
import pytest
import trimesh

import robowriter_dmc
from robowriter_dmc import options
from robowriter_dmc import runner
from robowriter_dmc.grading import bundle
from robowriter_dmc.planning import layout
from robowriter_dmc.planning import surfaces
from robowriter_dmc.planning.surfaces import shapes
from robowriter_dmc.rendering import render
from robowriter_dmc.tasks import ink as ink_lib
from tests import written

_TEXT = "Hi 42"
_FOLDER = tempfile.mkdtemp(prefix="robowriter-test-meshes-")
_PANEL, _VASE = (os.path.join(_FOLDER, name) for name in ("car_panel.stl", "vase.stl"))
shapes.car_panel().export(_PANEL)
shapes.vase().export(_VASE)
_SHAPES = {"panel": dict(mesh=_PANEL), "vase": dict(mesh=_VASE, project_along=(0, 1, 0))}


def _written(shape="panel", controller="builtin", pen="vertical"):
  """One episode on the panel or the vase, and its figures (each run once)."""
  return written.episode(controller, pen, surface="mesh", text=_TEXT, **_SHAPES[shape])


@pytest.mark.parametrize("shape, controller, pen", [("panel", "builtin", "vertical"),
                                                    ("panel", "builtin", "normal"),
                                                    ("panel", "builtin", "contact"),
                                                    ("vase", "builtin", "vertical"),
                                                    ("vase", "external", "vertical"),
                                                    ("vase", "builtin", "normal")])
def test_the_ink_follows_the_plan_on_the_mesh_and_every_check_passes(shape, controller, pen):
  env, run, figures = _written(shape, controller, pen)
  written.assert_written_as_text(env, run, figures)
  surface = env.task.surface
  assert isinstance(surface, surfaces.MeshSurface)
  ink = np.concatenate(env.task.ink_polylines())
  # On the mesh's faces themselves (trimesh's exact distance), on its label, and curving.
  _, distance, _ = trimesh.proximity.closest_point(surface.mesh, ink)
  assert distance.max() <= ink_lib.CONTACT_M and np.median(distance) < 2e-4
  on_label = env.task.on_layout(ink)
  x_min, y_min, x_max, y_max = env.task.sheet_bounds
  assert ((on_label[:, 0] >= x_min) & (on_label[:, 0] <= x_max) & (on_label[:, 1] >= y_min)
          & (on_label[:, 1] <= y_max)).all()
  assert np.ptp(surface.projection.to_layout(ink)[:, 2]) > 5e-4  # it does curve
  record = env.task.tip_record()
  inking = record["pen_down"].astype(bool) & (record["ink_width"] > 0)
  if pen == "vertical":  # along the projection: down on the panel, level into the vase
    np.testing.assert_allclose(record["pen_axis"][inking], np.broadcast_to(
        surface.projection.d, (inking.sum(), 3)), atol=0.02)
  if pen == "normal":  # along the smoothed normal, which does not jump at the faces' edges
    normals = surface.normal(record["tip"][inking])
    cosine = -(record["pen_axis"][inking] * normals).sum(axis=1)
    assert np.degrees(np.arccos(np.clip(cosine, -1, 1))).max() < 2.0
    turn = surfaces.normal_turn_deg_per_mm(record["pen_axis"][inking][::10],
                                           record["tip"][inking][::10])
    assert turn.max() < surfaces.MAX_NORMAL_TURN_DEG_PER_MM


def test_the_builtin_policy_writes_what_the_builtin_mode_writes():
  # On the vase, written level: the panel's external mode is the plane's, from above (and the
  # boundary's own tests step every mode through it).
  builtin, external = _written("vase")[0], _written("vase", "external")[0]
  np.testing.assert_array_equal(external.task.tip_record()["tip"],
                                builtin.task.tip_record()["tip"])


def test_the_mesh_stands_on_the_desk_and_its_label_is_where_the_pen_can_write():
  panel, vase = _written()[0].task, _written("vase")[0].task
  low = panel.surface.mesh.bounds[0]
  assert low[2] == pytest.approx(0.10)  # on the desk, under the desk's writing area's centre
  np.testing.assert_allclose(low[:2] + panel.surface.mesh.extents[:2] / 2,
                             layout.WritingArea().centre, atol=1e-9)
  # The panel's dome is gentle: all of it, less the margin, takes text from above.
  assert (panel.area.x_max_m - panel.area.x_min_m) == pytest.approx(0.4, abs=0.005)
  # The vase is written level, beyond the desk's area, where its side faces the arm within
  # 60 degrees, from 5 cm above the desk.
  assert vase.surface.projection.direction == (0.0, 1.0, 0.0)
  assert vase.area.y_min_m >= 0.15 - 1e-9
  corners = np.array([[vase.area.x_min_m, vase.area.y_min_m], [vase.area.x_max_m,
                                                                vase.area.y_max_m]])
  _, normals = vase.surface.cast(corners)
  assert np.degrees(vase.surface.projection.steepness_rad(normals)).max() <= 60.0


def test_a_mesh_in_memory_plans_what_its_file_plans_and_the_policys_mirror_does_too():
  from_file = _written()[0].task.plan
  in_memory = robowriter_dmc.load("plane_text", task_kwargs=dict(
      surface="mesh", text=_TEXT, mesh=trimesh.load_mesh(_PANEL))).task.plan
  mirrored = robowriter_dmc.load("plane_text", task_kwargs=options.inlined(dict(
      surface="mesh", text=_TEXT, mesh=_PANEL))).task.plan
  for plan in (in_memory, mirrored):
    assert plan.duration_s == from_file.duration_s
    np.testing.assert_array_equal(plan.table()["position"], from_file.table()["position"])


def test_a_moved_mesh_is_written_where_it_lies():
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(
      surface="mesh", text="Hi", mesh=_PANEL, surface_offset=(0.003, -0.002, 0.002, 0.0)))
  run = runner.run_episode(env)
  assert run.terminated and run.fault is None
  moved = env.task.actual_surface
  assert isinstance(moved, surfaces.Shifted)
  ink = np.concatenate(env.task.ink_polylines())
  assert np.abs(moved.signed_distance(ink)).max() <= ink_lib.CONTACT_M
  # Not on the planned mesh: 2 mm higher, 3 mm along x.
  assert np.median(env.task.surface.signed_distance(ink)) > 1e-3


def test_the_meshs_own_camera_shows_the_ink_on_its_label():
  written = _written("vase")[0]
  fresh = robowriter_dmc.load("plane_text", task_kwargs=dict(surface="mesh", text=_TEXT,
                                                             **_SHAPES["vase"]))
  fresh.reset()
  before, after = (render.render_task(env, "mesh/close_up", 320, 240) for env in (fresh, written))
  inked = (before.mean(axis=2) > 200) & (after.mean(axis=2) < 120)
  assert inked.sum() > 100, inked.sum()


def _file(name, data):
  path = os.path.join(_FOLDER, name)
  with open(path, "wb") as f:
    f.write(data)
  return path


def _facing_down():
  """One square facing down: nothing for a pen from above."""
  square = trimesh.Trimesh([[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0]],
                           [[0, 2, 1], [0, 3, 2]])
  return _file("facing_down.stl", square.export(file_type="stl"))


def _unoriented():
  """A box with one face turned inside out."""
  box = trimesh.creation.box((0.2, 0.2, 0.05))
  faces = box.faces.copy()
  faces[0] = faces[0][::-1]
  return _file("unoriented.stl", trimesh.Trimesh(box.vertices, faces, process=False).export(
      file_type="stl"))


@pytest.mark.parametrize("kwargs, words", [
    (dict(), "surface='mesh' takes mesh="),
    (dict(mesh=os.path.join(_FOLDER, "nowhere.stl")), "'nowhere.stl': no such file"),
    (dict(mesh=_file("notes.txt", b"solid")), "'notes.txt': a mesh is an .stl, .obj or .ply"),
    (dict(mesh=_file("garbage.ply", b"ply\nnot really\n")), "'garbage.ply' does not load"),
    (dict(mesh=_file("empty.obj", b"# nothing\n")), "'empty.obj'"),
    (dict(mesh=_unoriented()), "not consistently oriented"),
    (dict(mesh=_facing_down()), "no faces that the pen"),
    (dict(mesh=_PANEL, position=(2.0, 0.0, 0.1)), "outside the desk's writing area"),
    (dict(mesh=_PANEL, position=(0.0, 0.35)), "three numbers"),
    (dict(mesh=_PANEL, project_along=(0, 0, 1)), "points up"),
    (dict(mesh=_PANEL, project_along=(0, 0, 0)), "non-zero"),
    (dict(mesh=trimesh.creation.icosphere(3), mesh_scale=0.012), "bends by up to"),
    (dict(mesh=_VASE, project_along=(0, 1, 0), text="Hello World, UR5e!", height=0.05), "too"),
    (dict(mesh=_PANEL, mesh_scale=0.0), "mesh_scale"),
    (dict(mesh=3), "mesh takes"),
    (dict(mesh=_PANEL, surface_offset=(0, 0, 0, 0.1)), "mesh_yaw"),
    (dict(mesh=_PANEL, surface_offset=(0, 0, 0, 0, 0.01)), "radius"),
    (dict(mesh=_PANEL, radius=0.04), "radius is an option of the sphere and the cylinder"),
])
def test_bad_meshes_and_options_are_a_value_error_before_anything_runs(kwargs, words):
  with pytest.raises(ValueError, match=words):
    robowriter_dmc.load("plane_text", task_kwargs=dict(dict(text="Hi", surface="mesh"),
                                                       **kwargs))


@pytest.mark.parametrize("kwargs", [dict(mesh=_PANEL), dict(project_along=(0, 1, 0)),
                                    dict(mesh_scale=2.0)])
def test_a_meshs_options_on_another_surface_are_a_value_error(kwargs):
  with pytest.raises(ValueError, match="an option of the .*mesh surface"):
    robowriter_dmc.load("plane_text", task_kwargs=dict(text="Hi", surface="sphere", **kwargs))


def test_a_bundle_pictures_the_label_first_where_it_is_written_level():
  # Seen from above, the vase's label stands edge-on: its own camera takes the main picture.
  level, from_above = (robowriter_dmc.load("plane_text", task_kwargs=dict(
      surface="mesh", text=_TEXT, **_SHAPES[shape])) for shape in ("vase", "panel"))
  assert bundle.default_cameras(level) == ("mesh/close_up", *bundle.DEFAULT_CAMERAS)
  assert bundle.default_cameras(from_above) == (*bundle.DEFAULT_CAMERAS, "mesh/close_up")
  assert bundle.default_cameras(robowriter_dmc.load("plane_text")) == bundle.DEFAULT_CAMERAS
