"""InkML documents read into a `Recording`, as untrusted input.

The document is parsed by defusedxml with DTDs forbidden, after a size
check: no entity is ever expanded and no external resource is read, so an
entity bomb, an external entity naming a local file, or a 50 MB document is
a `ValueError` at once. Then:

- the pen-down traces are taken in document order, a `<traceGroup>`'s traces
  where the group stands (nesting order is writing order); traces of type
  "penUp" (the pen in the air) are counted and left out, those of type
  "indeterminate" are written;
- each trace is read with its context: its own `contextRef`, else its
  group's, else the current context, which a `<context>` element (or a
  bare `<traceFormat>` or `<inkSource>`) in the ink stream sets; without
  any, InkML's default format, X and Y;
- channels, units and resolutions are read as `channels` says; a trace's
  text as `trace_text` says.

Refused, each with a `ValueError` that names it: what is not well-formed
XML or not `<ink>`; a DTD; a reference to another document or to no
element; a context that refers to itself; canvas transforms; traces split
with `continuation`; a trace format that `channels.trace_format` refuses; a
value `trace_text.decode` refuses, or a `?` or `*` in X, Y, T or F; times
that run backwards; a force outside its declared range; a document without
a pen-down trace. Left out without a word: annotations, brushes, trace views
(they refer to traces already read), timestamps, and `<definitions>`'
traces, which only trace views show.
"""

import dataclasses
import xml.etree.ElementTree as ElementTree

import defusedxml
import defusedxml.ElementTree
import numpy as np

from robowriter_dmc import checked
from robowriter_dmc.planning.handwriting import channels as channels_lib
from robowriter_dmc.planning.handwriting import recording
from robowriter_dmc.planning.handwriting import trace_text

# The largest document read, bytes: every document a student hands in has the same cap.
MAX_BYTES = checked.MAX_DOCUMENT_BYTES
# traceGroups nest deeper than this only in a hostile file.
_MAX_GROUP_DEPTH = 64
_INKML = "http://www.w3.org/2003/InkML"
_XML_ID = "{http://www.w3.org/XML/1998/namespace}id"
_REFERRED = ("context", "traceFormat", "inkSource", "canvasTransform")


@dataclasses.dataclass(frozen=True)
class _Context:
  """The elements a trace's numbers are read with (None: InkML's defaults)."""
  trace_format: object = None
  ink_source: object = None


def _local(element):
  """An element's name if it is in InkML's namespace (or none), else None."""
  namespace, _, name = element.tag.rpartition("}")
  return name if namespace in ("", "{" + _INKML) else None


def _children(element, name):
  return [child for child in element if _local(child) == name]


def _identifier(element):
  return element.get(_XML_ID) or element.get("id")


def _parse(document):
  """The root element, parsed as untrusted XML."""
  try:
    root = defusedxml.ElementTree.fromstring(document, forbid_dtd=True)
  except defusedxml.DTDForbidden:
    raise ValueError("the InkML document has a DTD (<!DOCTYPE ...>); InkML needs none, and a DTD "
                     "can define entities that expand without bound or read local files, so it "
                     "is refused") from None
  except defusedxml.DefusedXmlException as error:
    raise ValueError(f"the InkML document uses entities or external references ({error!r}); "
                     "they are refused") from None
  except ElementTree.ParseError as error:
    raise ValueError(f"the InkML document is not well-formed XML: {error}") from None
  if _local(root) != "ink":
    raise ValueError(f"not an InkML document: its root element is <{root.tag}>, not <ink> (in "
                     f"the namespace {_INKML}, or in none)")
  return root


@dataclasses.dataclass(frozen=True)
class _Read:
  """A trace as read, with what the recording needs of it once every trace is read."""
  trace: recording.Trace
  loose_force: np.ndarray  # F to normalise by the recording's largest, or None
  force_scale: str
  channels: tuple


def _ink(values, channels, where):
  """(xy m, time s or None, force or None, force scale or None) of a trace's decoded values.

  A force with a declared range (or in %) comes back 0..1; one without,
  as given, for the recording to divide by its largest.
  """
  column = {channel.name: i for i, channel in enumerate(channels)}
  for name in channels_lib.READ:
    given = values[:, column[name]] if name in column else np.zeros(0)
    if not np.isfinite(given).all():
      point = int(np.flatnonzero(~np.isfinite(given))[0]) + 1
      raise ValueError(f"{where}: channel {name} has no value at point {point} ('?' or '*', "
                       "or a difference from one); the package needs every X, Y, T and F"
                       if np.isnan(given[point - 1]) else
                       f"{where}: channel {name}'s value at point {point} is too large to be "
                       "a number")
  x, y = (channels[column[n]] for n in ("X", "Y"))
  # InkML's Y runs down the page; + 0.0 keeps -0.0 out of the results.
  xy = np.stack([values[:, column["X"]] * x.si_per_value * x.sign,
                 -values[:, column["Y"]] * y.si_per_value * y.sign], axis=1) + 0.0
  time_s = values[:, column["T"]] * channels[column["T"]].si_per_value if "T" in column else None
  if "F" not in column:
    return xy, time_s, None, None
  f = channels[column["F"]]
  force = values[:, column["F"]]
  if f.force_range is not None:
    low, high = f.force_range
    outside = np.flatnonzero((force < low) | (force > high))
    if len(outside):
      raise ValueError(f"{where}: channel F gives {force[outside[0]]:g} at point "
                       f"{outside[0] + 1}, outside its range {low:g} to {high:g} "
                       f"({f.force_scale})")
    force = (force - low) / (high - low)
  elif force.min() < 0:
    raise ValueError(f"{where}: channel F gives {force.min():g}; a force without a declared "
                     "range must not be negative")
  return xy, time_s, force, f.force_scale


class _Reader:
  """One document's references, contexts and traces, read in one pass."""

  def __init__(self, root):
    self.ids = {}
    for element in root.iter():
      identifier = _identifier(element)
      if identifier and _local(element) in _REFERRED:
        if identifier in self.ids:
          raise ValueError(f"two elements of the InkML document have the id {identifier!r}")
        self.ids[identifier] = element
    self.formats = {}
    self.referred_contexts = {}
    self.traces, self.pen_up, self.count = [], 0, 0

  def referred(self, element, attribute, kind, where):
    """The element of `kind` that `element`'s `attribute` names, or None without one."""
    reference = element.get(attribute)
    if reference is None:
      return None
    if "#" in reference[1:] or not reference.strip("#"):
      raise ValueError(f"{where}: {attribute}={reference!r} points into another document (or "
                       "nowhere); the package reads only references within the document, '#id'")
    target = self.ids.get(reference.lstrip("#"))
    if target is None or _local(target) != kind:
      raise ValueError(f"{where}: {attribute}={reference!r} names no <{kind}> of the document")
    return target

  def context(self, element, base, seen=()):
    """The `_Context` a `<context>` element sets, on top of `base`."""
    where = f"context {_identifier(element)!r}" if _identifier(element) else "a <context>"
    target = self.referred(element, "contextRef", "context", where)
    if target is not None:
      if target is element or target in seen:
        raise ValueError(f"{where}: its contextRef leads back to itself")
      base = self.context_of(target, seen + (element,))
    transforms = _children(element, "canvasTransform") + [
        t for t in [self.referred(element, "canvasTransformRef", "canvasTransform", where)] if t]
    for transform in transforms:
      kinds = {m.get("type") for m in transform.iter() if _local(m) == "mapping"} - {"identity"}
      if kinds:
        raise ValueError(f"{where} maps its traces onto the canvas with a <canvasTransform> "
                         f"({', '.join(map(str, kinds))}); canvas transforms are not read")
    source = (_children(element, "inkSource") or [None])[0]
    if source is None:
      source = self.referred(element, "inkSourceRef", "inkSource", where)
    trace_format = (_children(element, "traceFormat") or [None])[0]
    if trace_format is None:
      trace_format = self.referred(element, "traceFormatRef", "traceFormat", where)
    if trace_format is None and source is not None:
      trace_format = (_children(source, "traceFormat") or [None])[0]
    return _Context(trace_format if trace_format is not None else base.trace_format,
                    source if source is not None else base.ink_source)

  def channels(self, context, user):
    """The context's `channels.Channel`s, built once per format and ink source.

    `user` names the trace that needs them first, for the errors of a format with no id.
    """
    key = (id(context.trace_format), id(context.ink_source))
    if key not in self.formats:
      element = context.trace_format
      if element is None:
        self.formats[key] = channels_lib.DEFAULT_FORMAT
        return self.formats[key]
      identifier = _identifier(element)
      where = f"traceFormat {identifier!r}" if identifier else f"{user}'s traceFormat"
      listed = []
      for child in element:
        if _local(child) == "channel":
          listed.append((child, False))
        elif _local(child) == "intermittentChannels":
          listed.extend((channel, True) for channel in _children(child, "channel"))
      resolutions = {}
      if context.ink_source is not None:
        for item in context.ink_source.iter():
          if _local(item) == "channelProperty" and item.get("name") == "resolution":
            resolutions[item.get("channel")] = channels_lib.resolution(item, where)
      self.formats[key] = channels_lib.trace_format(listed, resolutions, where)
    return self.formats[key]

  def trace(self, element, context):
    """Reads one trace into `self.traces`, or counts it as pen-up."""
    self.count += 1
    identifier = _identifier(element)
    where = f"trace {self.count}" + (f" (id {identifier!r})" if identifier else "")
    kind = element.get("type", "penDown")
    if kind == "penUp":
      self.pen_up += 1
      return
    if kind not in ("penDown", "indeterminate"):
      raise ValueError(f"{where} has type {kind!r}; InkML's are penDown, penUp, indeterminate")
    if element.get("continuation"):
      raise ValueError(f"{where} is one piece of a trace split in several "
                       f"(continuation={element.get('continuation')!r}); split traces are not "
                       "joined, so they are refused")
    referred = self.referred(element, "contextRef", "context", where)
    if referred is not None:
      context = self.context_of(referred)
    channels = self.channels(context, where)
    values = trace_text.decode("".join(element.itertext()), channels, where)
    xy, time_s, force, scale = _ink(values, channels, where)
    loose = scale == "recording maximum"
    try:
      trace = recording.Trace(xy, time_s, None if loose else force, identifier)
    except ValueError as error:
      raise ValueError(f"{where}: {error}") from None
    self.traces.append(_Read(trace, force if loose else None, scale, channels))

  def context_of(self, element, seen=()):
    """The `_Context` of a `<context>` an element refers to: it builds on InkML's defaults."""
    key = id(element)
    if key not in self.referred_contexts:
      self.referred_contexts[key] = self.context(element, _Context(), seen + (element,))
    return self.referred_contexts[key]

  def walk(self, root):
    """Reads every trace of the ink stream, in document order; no recursion, whatever the depth."""
    frames = [[iter(root), _Context(), 0]]  # children left, current context, traceGroup depth
    while frames:
      frame = frames[-1]
      element = next(frame[0], None)
      if element is None:
        frames.pop()
        continue
      name = _local(element)
      if name == "trace":
        self.trace(element, frame[1])
      elif name == "traceGroup":
        if frame[2] >= _MAX_GROUP_DEPTH:
          raise ValueError(f"traceGroups nest more than {_MAX_GROUP_DEPTH} deep")
        identifier = _identifier(element)
        where = f"traceGroup {identifier!r}" if identifier else "a traceGroup"
        referred = self.referred(element, "contextRef", "context", where)
        group = self.context_of(referred) if referred is not None else frame[1]
        frames.append([iter(element), group, frame[2] + 1])
      elif name == "context":
        frame[1] = self.context(element, frame[1])
      elif name == "traceFormat":
        frame[1] = dataclasses.replace(frame[1], trace_format=element)
      elif name == "inkSource":
        own = _children(element, "traceFormat")
        frame[1] = _Context(own[0] if own else frame[1].trace_format, element)
      # definitions, annotations, brushes, trace views, timestamps: no ink to write here

  def recording(self):
    if not self.traces:
      raise ValueError("the InkML document has no pen-down trace to write" + (
          f" (only {self.pen_up} of type penUp, the pen in the air)" if self.pen_up else ""))
    largest = max((read.loose_force.max() for read in self.traces
                   if read.loose_force is not None), default=0.0)
    traces = []
    for read in self.traces:
      if read.loose_force is not None and largest > 0:
        traces.append(dataclasses.replace(read.trace, force=read.loose_force / largest))
      else:  # a force that is 0 throughout, with no range, is a device without one: no force
        traces.append(read.trace)
    scales = [read.force_scale for read, trace in zip(self.traces, traces)
              if trace.force is not None]
    names = list(dict.fromkeys(c.name for read in self.traces for c in read.channels))
    declared = all(c.declared for read in self.traces for c in read.channels
                   if c.name in ("X", "Y"))
    return recording.Recording(
        traces=tuple(traces), channels=tuple(names),
        ignored_channels=tuple(n for n in names if n not in channels_lib.READ),
        units_declared=declared, force_scale=", ".join(dict.fromkeys(scales)) or None,
        pen_up_traces=self.pen_up)


def read(source):
  """Reads an InkML document: a recorded hand, in writing order.

  Args:
    source: the path of an InkML file (str or path-like), or the document
      itself as a string (it starts with "<") or bytes.

  Returns:
    A `recording.Recording`: the pen-down traces in metres (y up the page),
    seconds and 0..1 force, with the channels the document had.

  Raises:
    ValueError: naming what is wrong, for a missing file, a document over
      `MAX_BYTES` (`checked.document`), XML that is not well-formed or holds a DTD (entities),
      anything the module docstring lists as refused, and any channel,
      value or trace format the package cannot read.
  """
  document, words = checked.document("inkml", source, "InkML")
  root = _parse(document)
  reader = _Reader(root)
  reader.walk(root)
  return dataclasses.replace(reader.recording(), source=words)
