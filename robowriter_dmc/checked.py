"""Checks of one keyword argument's value, before anything is built or simulated.

Each check returns the value in its canonical type, or raises a `ValueError`
that names the parameter, the value it got and what it accepts. A flag takes
a `bool` only (`convex="no"` is an error, not True); a number is a real
`int` or `float` (not a `bool`, not a string), finite and in its range.
"""

import math
import numbers
import os

import numpy as np


def flag(name, value):
  """`value` if it is a bool (numpy's too), else a ValueError."""
  if isinstance(value, (bool, np.bool_)):
    return bool(value)
  raise ValueError(f"{name} takes True or False, got {value!r}")


def real(name, value, low=None, high=None, low_inclusive=True, unit=""):
  """`value` as a float if it is a finite real number in [low, high] (or (low, high]).

  Args:
    name: the parameter's name, for the message.
    value: what was given.
    low, high: the range; None leaves that side open.
    low_inclusive: whether `low` itself is allowed.
    unit: the unit, for the message.
  """
  accepted = range_text(low, high, low_inclusive, unit)
  if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
    raise ValueError(f"{name} takes a number {accepted}, got {value!r}")
  number = float(value)
  below = low is not None and (number < low or (number == low and not low_inclusive))
  above = high is not None and number > high
  if not math.isfinite(number) or below or above:
    raise ValueError(f"{name} takes a finite number {accepted}, got {value!r}")
  return number


def string(name, value, accepted="a string"):
  """`value` if it is a str, else a ValueError."""
  if isinstance(value, str):
    return value
  raise ValueError(f"{name} takes {accepted}, got {value!r}")


def choice(name, value, choices):
  """`value` if it is one of `choices` (strings), else a ValueError listing them."""
  if isinstance(value, str) and value in choices:
    return value
  raise ValueError(f"{name} must be one of {tuple(choices)}, got {value!r}")


def seed(value):
  """`random`: None, an int in [0, 2**32), or a `numpy.random.RandomState`."""
  if value is None or isinstance(value, np.random.RandomState):
    return value
  if (isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))
      and 0 <= value < 2**32):
    return int(value)
  raise ValueError("random takes None, an int seed in [0, 2**32) or a numpy.random.RandomState, "
                   f"got {value!r}")


# A document a student hands in (a drawing, a recording of their hand): at most this large, so
# that a file past it (a 50 MB one) is refused unread. A signature's InkML is a few kB, a busy
# drawing's SVG well under 1 MB.
MAX_DOCUMENT_BYTES = 4_000_000


def is_inline_document(value):
  """Whether a document option's string is the (XML) document itself, not a file's path."""
  return value.lstrip("\ufeff \t\r\n").startswith("<")


def document(name, value, what="XML"):
  """(the bytes, what they are in words) of a keyword that takes a file's path or the document.

  Args:
    name: the keyword, for the messages.
    value: the document itself (a string starting with "<", or bytes), or
      a file's path (a string or an `os.PathLike`).
    what: the kind of document, for the messages ("SVG", "InkML").

  Raises:
    ValueError: not one of those, no such file, or more than
      `MAX_DOCUMENT_BYTES` (checked before a file is read).
  """
  accepted = f"a file's path or the {what} itself (a string starting with '<')"
  if isinstance(value, bytes):
    source, data = f"an {what} document", value
  elif isinstance(value, str) and is_inline_document(value):
    source = f"an {what} string"
    if len(value) > MAX_DOCUMENT_BYTES:  # more bytes than characters: refused unencoded
      raise ValueError(_too_large(source, len(value)))
    try:  # surrogateescape: a file's bytes handed on as a string (`options.inlined`) come back
      data = value.encode("utf-8", "surrogateescape")
    except UnicodeEncodeError as error:
      raise ValueError(f"{source} has what is not text: {error.reason} at character "
                       f"{error.start}") from None
  elif isinstance(value, (str, os.PathLike)):
    path = os.fspath(value)
    source = f"the {what} file {path[:200]!r}"
    if not os.path.exists(path):
      raise ValueError(f"{name}={path[:200]!r}: no such file; {name} takes {accepted}")
    if not os.path.isfile(path):
      raise ValueError(f"{name}={path[:200]!r} is not a file; {name} takes {accepted}")
    if os.path.getsize(path) > MAX_DOCUMENT_BYTES:
      raise ValueError(_too_large(source, os.path.getsize(path)))
    try:
      with open(path, "rb") as f:
        data = f.read(MAX_DOCUMENT_BYTES + 1)  # a file that grew since: still no more than this
    except OSError as error:
      raise ValueError(f"{source} cannot be read: {error.strerror}") from None
  else:
    raise ValueError(f"{name} takes {accepted}, got {type(value).__name__} {value!r:.80}")
  if len(data) > MAX_DOCUMENT_BYTES:
    raise ValueError(_too_large(source, len(data)))
  return data, source


def _too_large(source, size):
  return (f"{source} is {size / 1e6:.1f} MB, more than a document handed in may be "
          f"({MAX_DOCUMENT_BYTES / 1e6:g} MB): simplify it, or remove what is not drawn "
          "(embedded images, metadata)")


def range_text(low, high, low_inclusive=True, unit=""):
  """A range in words for a message: "in [0.85, 100] m", "> 0 s"."""
  unit = f" {unit}" if unit else ""
  if low is None and high is None:
    return ""
  if high is None:
    return f"{'>=' if low_inclusive else '>'} {low:g}{unit}"
  if low is None:
    return f"<= {high:g}{unit}"
  return f"in {'[' if low_inclusive else '('}{low:g}, {high:g}]{unit}"
