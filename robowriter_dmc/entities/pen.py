"""A pen for the flange, from `xml/pen.xml`: axis along the flange z, tip 0.12 m out."""

from dm_control import composer
from dm_control import mjcf

from robowriter_dmc import assets


class Pen(composer.Entity):
  """A pen whose `tip` site is the point that writes."""

  def _build(self, name="pen"):
    self._mjcf_root = mjcf.from_path(assets.xml_path("pen.xml"))
    self._mjcf_root.model = name
    self._tip = self._mjcf_root.find("site", "tip")

  @property
  def mjcf_model(self):
    return self._mjcf_root

  @property
  def tip_site(self):
    return self._tip
