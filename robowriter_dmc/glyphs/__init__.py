"""Glyph sources and the choice of a source for each character.

By default a character comes from the first source that holds it, in the
order of `SOURCES`: the hand-built grid font for Latin letters, digits and
basic punctuation, then KanjiVG for Chinese characters, kanji and kana.
"""

from robowriter_dmc.glyphs import grid
from robowriter_dmc.glyphs import kanjivg
from robowriter_dmc.glyphs.glyph import Glyph

_LOADERS = {grid.SOURCE: grid.load, kanjivg.SOURCE: kanjivg.load}
SOURCES = tuple(_LOADERS)

__all__ = ["Glyph", "SOURCES", "glyphs_for", "supported_description"]


def supported_description():
  """A sentence saying which characters the sources hold."""
  kanji = ("KanjiVG's Chinese characters, kanji and kana" if kanjivg.data_dir()
           else "no KanjiVG characters (the `kanjivg` package is not installed)")
  return f"the grid font's {grid.characters()!r} and space, and {kanji}"


def glyphs_for(text):
  """Looks up a glyph for every character of `text` except whitespace.

  Args:
    text: the text to write.

  Returns:
    A dict from each distinct non-whitespace character to its `Glyph`.

  Raises:
    ValueError: if some characters are in no source; the message lists every
      such character and the sources tried.
  """
  found, missing = {}, []
  for char in dict.fromkeys(text):
    if char.isspace():
      continue
    glyph = next((g for g in (load(char) for load in _LOADERS.values()) if g), None)
    if glyph is None:
      missing.append(char)
    else:
      found[char] = glyph
  if missing:
    listed = ", ".join(f"{c!r} (U+{ord(c):04X})" for c in missing)
    raise ValueError(f"no glyph for {listed} in the sources tried "
                     f"({', '.join(SOURCES)}); supported: {supported_description()}")
  return found
