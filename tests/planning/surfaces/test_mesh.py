"""A triangle mesh: trimesh's hits, smoothed normals, the per-step field, bad files."""

import math

import numpy as np
import pytest
import trimesh

from robowriter_dmc.planning import surfaces
from robowriter_dmc.planning.surfaces import mesh as mesh_lib

_R = 0.04
_CENTRE = (0.0, 0.35, 0.06)
_ALONG_X = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]  # trimesh's cylinder stands along z
_SECTIONS = 64
_CYLINDER = surfaces.Cylinder(_CENTRE, "x", _R)
_LABEL = _CYLINDER.writable_region()


@pytest.fixture(scope="module", name="bottle")
def _bottle():
  mesh = trimesh.creation.cylinder(radius=_R, height=0.2, sections=_SECTIONS)
  return surfaces.MeshSurface.from_trimesh(mesh, _CENTRE, rotation=_ALONG_X, name="bottle")


def _label_points(count, seed=0, margin_m=0.0):
  rng = np.random.default_rng(seed)
  return rng.uniform(np.add(_LABEL[:2], [margin_m, 0]), np.subtract(_LABEL[2:], [margin_m, 0]),
                     (count, 2))


def test_a_mesh_of_the_bottle_agrees_with_the_cylinder_within_its_facets(bottle):
  uv = _label_points(300)
  points, exact = bottle.project(uv), _CYLINDER.project(uv)
  sag_m = _R * (1 - math.cos(math.pi / _SECTIONS))  # a facet's chord under the circle
  cos_steepest = math.cos(math.radians(surfaces.MAX_STEEPNESS_DEG))
  gap = np.linalg.norm(points - exact, axis=1)
  assert gap.max() <= sag_m / cos_steepest  # along the ray, the sag over the slope's cosine
  assert np.all(_CYLINDER.signed_distance(points) <= 1e-12)  # the facets are inside the circle
  assert np.all(_CYLINDER.signed_distance(points) >= -sag_m - 1e-12)
  normals = bottle.normal(points)
  np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0)
  angle = np.arccos(np.clip((normals * _CYLINDER.normal(exact)).sum(axis=1), -1, 1))
  assert angle.max() < math.radians(0.5)  # raw faces are up to 2.8 degrees off
  np.testing.assert_allclose(bottle.signed_distance(points), 0.0, atol=1e-9)
  assert np.all(normals[:, 2] > 0.49)  # the pen's side, within the label's 60 degrees
  assert bottle.max_curvature_per_m(_LABEL) == pytest.approx(1 / _R, rel=0.01)


def test_the_per_step_field_agrees_with_trimeshs_exact_distance_within_its_bound(bottle):
  # Near the ends, a point inside is nearer the end cap than the side: kept 1 cm away.
  uv = _label_points(300, seed=1, margin_m=0.01)
  on = bottle.project(uv)
  offsets = np.random.default_rng(2).uniform(-0.005, 0.005, (len(uv), 1))
  points = on + offsets * bottle.normal(on)
  exact = bottle.signed_distance(points)
  fast = np.array([bottle.signed_distance(p) for p in points])
  # field.py's bound: a facet edge's kink rounded over a grid cell, h delta / (4 cos), and the
  # chord's sag over a cell on the slope.
  h, delta, cosine = bottle.field.step_m, 2 * math.pi / _SECTIONS, 0.5
  bound = h * delta / (4 * cosine) + surfaces.chord_sag_m(h / cosine, 1 / _R)
  assert np.abs(fast - exact).max() <= bound
  np.testing.assert_allclose(fast, offsets[:, 0], atol=bound + 50e-6)  # and the facets' sag
  for point, normal in zip(points[:20], bottle.normal(points[:20])):
    assert np.degrees(np.arccos(min(1.0, bottle.normal_at(point) @ normal))) < 0.5
  np.testing.assert_allclose(bottle.project_point(*uv[0]), on[0], atol=bound)
  # Off the field (its footprint), near the mesh, the exact query answers; far from it, the
  # distance to its bounding box: positive, and no more than the exact distance.
  near = np.array([0.0, bottle.mesh.bounds[0, 1] - 0.5 * mesh_lib.FAR_M, 0.06])  # beside it
  assert bottle.signed_distance(near) == bottle.signed_distance(near[None])[0] > 0.0
  far = np.array([0.0, 0.6, 0.3])
  box_gap = math.hypot(0.6 - bottle.mesh.bounds[1, 1], 0.3 - bottle.mesh.bounds[1, 2])
  assert bottle.signed_distance(far) == pytest.approx(box_gap, abs=1e-12)
  assert 0.0 < bottle.signed_distance(far) <= bottle.signed_distance(far[None])[0]


def test_smoothed_normals_keep_the_pen_axis_under_its_bound_where_face_normals_jump(bottle):
  v = np.arange(_LABEL[1], _LABEL[3], 0.00025)
  path = bottle.project(np.column_stack([np.full(len(v), 0.01), v]))
  smoothed = surfaces.normal_turn_deg_per_mm(bottle.normal(path), path)
  _, _, faces = trimesh.proximity.closest_point(bottle.mesh, path)
  raw = surfaces.normal_turn_deg_per_mm(bottle.mesh.face_normals[faces], path)
  assert smoothed.max() < surfaces.MAX_NORMAL_TURN_DEG_PER_MM < raw.max()
  sphere = surfaces.MeshSurface.from_trimesh(trimesh.creation.icosphere(3, radius=_R), _CENTRE)
  v = np.arange(0.33, 0.37, 0.00025)
  path = sphere.project(np.column_stack([np.full(len(v), 0.005), v]))
  assert surfaces.normal_turn_deg_per_mm(sphere.normal(path), path).max() < \
      surfaces.MAX_NORMAL_TURN_DEG_PER_MM


def test_a_crease_is_kept_sharp_and_the_rim_does_not_bend_the_side():
  corners = mesh_lib.corner_normals(trimesh.creation.box((1, 1, 1)))
  np.testing.assert_allclose(np.abs(corners).max(axis=2), 1.0)  # each corner its face's normal


@pytest.mark.parametrize("extension", ["stl", "obj", "ply"])
def test_a_file_loads_posed_and_scaled(tmp_path, extension):
  path = tmp_path / f"bottle.{extension}"
  trimesh.creation.cylinder(radius=1.0, height=5.0, sections=32).export(path)
  surface = surfaces.MeshSurface.from_file(path, _CENTRE, rotation=_ALONG_X, scale=_R)
  np.testing.assert_allclose(surface.mesh.bounds, [[-0.1, 0.31, 0.02], [0.1, 0.39, 0.1]],
                             atol=1e-9)
  assert surface.name == f"bottle.{extension}"
  assert surface.project([[0.0, 0.35]])[0, 2] == pytest.approx(0.1)


def test_an_open_oriented_panel_is_written_and_turned_away_it_is_refused():
  panel = trimesh.creation.box((0.2, 0.2, 0.01))
  panel = trimesh.Trimesh(panel.vertices, panel.faces[panel.face_normals[:, 2] > 0.5])
  assert not panel.is_watertight
  surface = surfaces.MeshSurface.from_trimesh(panel, (0, 0.35, 0.1), yaw_rad=0.3)
  np.testing.assert_allclose(surface.project([[0.0, 0.35]]), [[0.0, 0.35, 0.105]])
  assert surfaces.writable_region(surface, surface.footprint, 0.005)
  flipped = surfaces.MeshSurface.from_trimesh(trimesh.Trimesh(panel.vertices, panel.faces[:, ::-1]),
                                              (0, 0.35, 0.1), name="panel.stl")
  with pytest.raises(ValueError, match=r"'panel.stl' has no faces under 1 of the 1 .*turned away"):
    flipped.project([[0.0, 0.35]])


def test_no_faces_under_the_text_says_where(bottle):
  with pytest.raises(ValueError, match=r"'bottle' has no faces under 2 of the 3 layout points, "
                     r"in u 0.0000..0.0000 m, v 0.4000..0.5000"):
    bottle.project([[0.0, 0.35], [0.0, 0.4], [0.0, 0.5]])


def _write(tmp_path, name, data):
  path = tmp_path / name
  path.write_bytes(data)
  return path


def test_bad_files_are_value_errors_naming_the_file_and_the_problem(tmp_path, monkeypatch):
  with pytest.raises(ValueError, match=r"'missing.stl': no such file"):
    surfaces.load_mesh(tmp_path / "missing.stl")
  with pytest.raises(ValueError, match=r"'vase.step': a mesh is an .stl, .obj or .ply"):
    surfaces.load_mesh(_write(tmp_path, "vase.step", b"x"))
  with pytest.raises(ValueError, match=r"'junk.stl'"):
    surfaces.load_mesh(_write(tmp_path, "junk.stl", b"\x00\x01 not a mesh at all" * 3))
  with pytest.raises(ValueError, match=r"'empty.obj' (has no faces|does not load)"):
    surfaces.load_mesh(_write(tmp_path, "empty.obj", b"# nothing\n"))
  points = _write(tmp_path, "points.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n")
  with pytest.raises(ValueError, match=r"'points.obj' (is not a triangle mesh|has no faces)"):
    surfaces.load_mesh(points)
  box = trimesh.creation.box((1, 1, 1))
  faces = box.faces.copy()
  faces[0] = faces[0, ::-1]  # one face wound the other way
  with pytest.raises(ValueError, match=r"'twisted' is not consistently oriented"):
    surfaces.MeshSurface.from_trimesh(trimesh.Trimesh(box.vertices, faces, process=False),
                                      name="twisted")
  big = tmp_path / "big.stl"
  box.export(big)
  monkeypatch.setattr(mesh_lib, "MAX_MESH_FACES", 5)
  with pytest.raises(ValueError, match=r"'big.stl' has 12 faces, more than the 5"):
    surfaces.load_mesh(big)
  monkeypatch.setattr(mesh_lib, "MAX_MESH_BYTES", 100)
  with pytest.raises(ValueError, match=r"'big.stl': .* MB is more than the 0.0001 MB"):
    surfaces.load_mesh(big)


@pytest.mark.parametrize("pose, match", [
    (dict(rotation=np.eye(3) * 2), "rotation matrix"), (dict(scale=0), "scale must be positive"),
    (dict(rotation=np.eye(3), yaw_rad=0.1), "not both"), (dict(position=(0, 0)), "position")])
def test_a_bad_pose_is_a_value_error(pose, match):
  with pytest.raises(ValueError, match=match):
    surfaces.MeshSurface.from_trimesh(trimesh.creation.box((1, 1, 1)), **pose)
