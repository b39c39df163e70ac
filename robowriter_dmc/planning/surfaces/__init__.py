"""Writing surfaces: where a point of the flat layout lands in space.

Text is laid out in the writing area's plane, then projected onto a surface
along a direction (`projection.Projection`): straight down by default, the
course brief's orthographic projection. Each surface maps layout points onto
itself, gives its normal on the pen's side, and measures how far a point is
above it. docs/surfaces.md gives the formulas and their bounds.
"""

from robowriter_dmc.planning.surfaces.plane import Plane
from robowriter_dmc.planning.surfaces.sphere import Sphere

__all__ = ["Plane", "Sphere"]
