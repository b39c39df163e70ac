"""A writer's recorded hand: InkML documents read into pen-down traces in metres and seconds.

`read(source)` takes the path of an InkML file, or the document itself, and
returns a `Recording`: the traces in writing order, each with its points in
metres, its times in seconds and its pen force as 0..1 where the document
has them. `SAMPLES` names the InkML documents that ship with the package
(`samples/README.md` says where each came from); `sample_path(name)` finds
one. Nothing here needs a simulator.
"""

import importlib.resources

from robowriter_dmc.planning.handwriting.channels import FORCE_SCALES
from robowriter_dmc.planning.handwriting.inkml import MAX_BYTES
from robowriter_dmc.planning.handwriting.inkml import read
from robowriter_dmc.planning.handwriting.recording import Recording
from robowriter_dmc.planning.handwriting.recording import Trace

# The shipped samples: name -> what it is (samples/README.md has their sources and licences).
SAMPLES = {
    "li_ang": "\"Li Ang\" written here from the package's own Hershey script glyphs, with a "
              "synthetic pen force (heavy at each stroke's start, light at its tail) and times "
              "from a pen's speed",
    "bdalab_loops": "a real recording from a Wacom tablet: loops written by hand, with time, "
                    "force, tilt and the pen's moves in the air (BDALab, MIT licence)",
}

# The sample the handwriting tasks write when given no InkML: the brief's own name.
DEFAULT_SAMPLE = "li_ang"

__all__ = ["DEFAULT_SAMPLE", "FORCE_SCALES", "MAX_BYTES", "Recording", "SAMPLES", "Trace", "read",
           "sample_path"]


def sample_path(name):
  """The path of the shipped sample `name` (a key of `SAMPLES`), as a `pathlib.Path`."""
  if name not in SAMPLES:
    raise ValueError(f"no InkML sample {name!r}; the samples are {', '.join(SAMPLES)}")
  return importlib.resources.files(__package__).joinpath("samples", f"{name}.inkml")
