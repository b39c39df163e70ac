"""Writing surfaces: where a point of the flat layout lands in space.

Text is laid out in the writing area's plane, then projected onto a surface
along a direction (`Projection`): straight down by default, the course
brief's orthographic projection. Each surface maps layout points onto itself
(`project`, `project_point`), gives its normal on the pen's side (`normal`,
`normal_at`) and measures how far a point is above it (`signed_distance`).
docs/surfaces.md gives the formulas and their bounds.

The mesh's names load trimesh (and networkx, shapely: 0.9 s) when first
used, not with the package: a task on another surface never needs them.
"""

import importlib

from robowriter_dmc.planning.surfaces.cylinder import Cylinder
from robowriter_dmc.planning.surfaces.measures import chord_sag_m
from robowriter_dmc.planning.surfaces.measures import MAX_NORMAL_TURN_DEG_PER_MM
from robowriter_dmc.planning.surfaces.measures import normal_turn_deg_per_mm
from robowriter_dmc.planning.surfaces.measures import writable_region
from robowriter_dmc.planning.surfaces.plane import Plane
from robowriter_dmc.planning.surfaces.projection import DOWN
from robowriter_dmc.planning.surfaces.projection import MAX_STEEPNESS_DEG
from robowriter_dmc.planning.surfaces.projection import Projection
from robowriter_dmc.planning.surfaces.shifted import Shifted
from robowriter_dmc.planning.surfaces.sphere import Sphere

__all__ = ["Cylinder", "DOWN", "MAX_NORMAL_TURN_DEG_PER_MM", "MAX_STEEPNESS_DEG", "Plane",
           "Projection", "Shifted", "Sphere", "chord_sag_m", "normal_turn_deg_per_mm",
           "writable_region"]

_MESH_NAMES = ("MAX_MESH_BYTES", "MAX_MESH_FACES", "MeshSurface", "load_mesh")
__all__ += list(_MESH_NAMES)


def __getattr__(name):
  if name in _MESH_NAMES:
    return getattr(importlib.import_module(f"{__name__}.mesh"), name)
  raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
