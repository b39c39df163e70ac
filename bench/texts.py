"""Long English texts of a given length, for the benchmarks."""

_WORDS = ("the quick brown fox jumps over the lazy dog while a robot arm writes every letter "
          "of it with a pen on paper and on a sphere ").split()


def text_of(length):
  """Words, wrapped by the task, `length` characters long."""
  words, text = iter(_WORDS * 100), ""
  while len(text) < length:
    text = (text + " " + next(words)).strip()
  return text[:length].rstrip() + "." if len(text) > length else text
