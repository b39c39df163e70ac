"""Two meshes to write on, built with trimesh: a vase and a car's door panel.

They are what a student might bring as an STL, made here so the bench, the
tests and the notebooks need no file of ours: save one with
`mesh.export("vase.stl")` and pass its path as a task's `mesh=`. Both are
closed and outward-facing, in metres, standing on z = 0 and centred on the z
axis.
"""

import numpy as np
import trimesh


def vase(height_m=0.22, waist_radius_m=0.045, belly_m=0.02, sections=96, rings=45):
  """A vase: a surface of revolution about z, its belly `belly_m` wider than its waist.

  The profile r(z) = waist + belly sin(1.2 pi z / height) swells to its
  widest at 42% of the height, then narrows toward the neck, closed at the
  foot and the top. Round it the curvature is 1/r (15 to 22 per m, the 4 cm
  mug's 25); along it at most belly (1.2 pi / height)^2, 12 per m.

  Args:
    height_m: from the foot to the top, m.
    waist_radius_m: the radius at the foot, m.
    belly_m: how much wider it swells, m.
    sections: vertices round it (96: a 6.5 cm belly's facets sag 35 um).
    rings: vertices up its profile.
  """
  z = np.linspace(0.0, height_m, rings)
  radius = waist_radius_m + belly_m * np.sin(1.2 * np.pi * z / height_m)
  profile = np.column_stack([np.r_[0.0, radius, 0.0], np.r_[0.0, z, height_m]])
  return trimesh.creation.revolve(profile, sections=sections)


def car_panel(size_m=(0.4, 0.3), radii_m=(1.0, 0.6), thickness_m=0.01, step_m=0.01):
  """A gently doubly-curved panel, a car door's skin: a slab whose top is a dome.

  The top is z = thickness - x^2 / (2 Rx) - y^2 / (2 Ry) over the
  rectangle, its highest point over the origin; the bottom lies a thickness
  under it. Its curvatures are 1/Rx along x and 1/Ry along y.

  Args:
    size_m: (along x, along y), m.
    radii_m: (Rx, Ry), the top's radii of curvature, m.
    thickness_m: the slab's thickness, m.
    step_m: the grid's spacing, m.
  """
  nx, ny = (int(round(s / step_m)) + 1 for s in size_m)
  x, y = np.meshgrid(np.linspace(-size_m[0] / 2, size_m[0] / 2, nx),
                     np.linspace(-size_m[1] / 2, size_m[1] / 2, ny))
  top = np.column_stack([x.ravel(), y.ravel(),
                         thickness_m - x.ravel()**2 / (2 * radii_m[0])
                         - y.ravel()**2 / (2 * radii_m[1])])
  bottom = top - [0.0, 0.0, thickness_m]
  index = np.arange(nx * ny).reshape(ny, nx)
  a, b, c, d = index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]
  quads = np.stack([a, b, c, d], axis=-1).reshape(-1, 4)
  top_faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
  rim = np.concatenate([index[0, :], index[1:, -1], index[-1, -2::-1], index[-2:0:-1, 0]])
  rim_next = np.roll(rim, -1)
  n = nx * ny
  side_faces = np.concatenate([np.stack([rim, rim_next, rim + n], axis=1),
                               np.stack([rim_next, rim_next + n, rim + n], axis=1)])
  faces = np.concatenate([top_faces, top_faces[:, ::-1] + n, side_faces])
  mesh = trimesh.Trimesh(np.concatenate([top, bottom]), faces, process=True)
  mesh.fix_normals()  # outward, whichever way the rim runs
  mesh.vertices[:, 2] -= mesh.bounds[0, 2]  # standing on z = 0
  return mesh
