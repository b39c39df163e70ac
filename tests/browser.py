"""Headless Chromium for the tests, driven through the DevTools protocol.

`with open_page(url) as page:` loads a page in a fresh browser and profile,
then gives its console errors, the values of JavaScript expressions, and
screenshots. Every wait has a timeout, so a hung browser fails a test
rather than hanging it; the browser and its profile go away afterwards.
"""

import base64
import contextlib
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import tempfile
import time

import pytest
import websocket

CHROMIUM = shutil.which("chromium")
SKIP_REASON = "needs Debian's chromium, which .ci/system-packages installs"
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason=SKIP_REASON)

TIMEOUT_S = 30.0
_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
          "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--remote-debugging-port=0")


class BrowserError(RuntimeError):
  """The browser refused a command, or a script threw."""


class Page:
  """One tab, through a session on the browser's DevTools socket.

  Attributes:
    console_errors: one line per console.error (or failed console.assert),
      uncaught exception, and browser log entry at level "error" (such as a
      file that fails to load), in the order they came.
  """

  def __init__(self, socket, session_id, timeout_s):
    self._socket, self._session_id, self._timeout_s = socket, session_id, timeout_s
    self._last_id = 0
    self._events = set()
    self.console_errors = []

  def _receive(self, deadline):
    remaining_s = deadline - time.monotonic()
    if remaining_s <= 0:
      raise TimeoutError("the browser did not answer in time")
    self._socket.settimeout(remaining_s)
    try:
      message = json.loads(self._socket.recv())
    except websocket.WebSocketTimeoutException as error:
      raise TimeoutError("the browser did not answer in time") from error
    if message.get("sessionId") == self._session_id and "method" in message:
      self._note(message["method"], message.get("params", {}))
    return message

  def _note(self, method, params):
    self._events.add(method)
    if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
      words = [str(arg.get("value", arg.get("description", ""))) for arg in params.get("args", [])]
      self.console_errors.append("console.error: " + " ".join(words))
    elif method == "Runtime.exceptionThrown":
      details = params.get("exceptionDetails", {})
      text = details.get("exception", {}).get("description") or details.get("text", "")
      self.console_errors.append("uncaught: " + text)
    elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
      entry = params["entry"]
      self.console_errors.append(f"log: {entry.get('text', '')} {entry.get('url', '')}".rstrip())

  def send(self, method, timeout_s=None, **params):
    """Sends one DevTools command to the tab and returns its result."""
    self._last_id += 1
    command_id = self._last_id
    message = dict(id=command_id, method=method, params=params)
    if self._session_id is not None:
      message["sessionId"] = self._session_id
    self._socket.send(json.dumps(message))
    deadline = time.monotonic() + (timeout_s or self._timeout_s)
    while True:
      message = self._receive(deadline)
      if message.get("id") == command_id:
        if "error" in message:
          raise BrowserError(f"{method}: {message['error']}")
        return message.get("result", {})

  def wait_for(self, method, timeout_s=None):
    """Waits until the tab has sent event `method` (since `navigate` began)."""
    deadline = time.monotonic() + (timeout_s or self._timeout_s)
    while method not in self._events:
      self._receive(deadline)

  def navigate(self, url):
    """Loads `url` (a URL, or a local file's path) and waits for its load event and images."""
    if isinstance(url, os.PathLike) or not re.match(r"[a-zA-Z][a-zA-Z0-9+.-]+:", url):
      url = pathlib.Path(url).resolve().as_uri()
    self._events.clear()
    result = self.send("Page.navigate", url=url)
    if result.get("errorText"):
      raise BrowserError(f"{url}: {result['errorText']}")
    self.wait_for("Page.loadEventFired")
    # Lazy images on screen may still be on their way after the load event.
    self.evaluate("""Promise.all(Array.from(document.images)
        .filter(image => !image.complete && image.getBoundingClientRect().top < innerHeight)
        .map(image => new Promise(done => {
          image.addEventListener("load", done); image.addEventListener("error", done); })))""")
    self.settle()

  def settle(self, quiet_s=0.2):
    """Takes in events until none has come for `quiet_s` (up to the timeout)."""
    deadline = time.monotonic() + self._timeout_s
    with contextlib.suppress(TimeoutError):
      while time.monotonic() < deadline:
        self._receive(min(deadline, time.monotonic() + quiet_s))

  def evaluate(self, expression, timeout_s=None):
    """The value of a JavaScript expression in the page (promises are awaited)."""
    result = self.send("Runtime.evaluate", timeout_s=timeout_s, expression=expression,
                       returnByValue=True, awaitPromise=True)
    if "exceptionDetails" in result:
      details = result["exceptionDetails"]
      raise BrowserError(details.get("exception", {}).get("description") or details.get("text"))
    return result["result"].get("value")

  def screenshot(self, path, full_page=False):
    """Saves a PNG of the viewport (or of the whole page) to `path`."""
    result = self.send("Page.captureScreenshot", format="png", captureBeyondViewport=full_page)
    pathlib.Path(path).write_bytes(base64.b64decode(result["data"]))


def _browser_url(process, profile, deadline):
  """The browser's DevTools socket, once Chromium has written DevToolsActivePort."""
  port_file = os.path.join(profile, "DevToolsActivePort")
  while time.monotonic() < deadline:
    if process.poll() is not None:
      raise BrowserError(f"chromium exited with code {process.returncode}")
    try:
      with open(port_file, encoding="utf-8") as f:
        port, path = f.read().split()[:2]
      return f"ws://127.0.0.1:{port}{path}"
    except (FileNotFoundError, ValueError):  # not there yet, or half written
      time.sleep(0.05)
  raise TimeoutError("chromium did not start its DevTools server in time")


def _stop(process):
  if process.poll() is None:
    process.terminate()
    try:
      process.wait(timeout=10)
    except subprocess.TimeoutExpired:
      process.kill()
      process.wait(timeout=10)
  with contextlib.suppress(ProcessLookupError, PermissionError):
    os.killpg(process.pid, signal.SIGKILL)  # helpers left in the group it was started in


@contextlib.contextmanager
def open_page(url, width_px=1280, height_px=900, timeout_s=TIMEOUT_S):
  """Yields a `Page` with `url` loaded in a fresh headless Chromium.

  Args:
    url: a URL, or a local file's path.
    width_px: the viewport's width.
    height_px: the viewport's height.
    timeout_s: the longest any one wait may take (start, command, load).

  Skips the test if there is no chromium.
  """
  if CHROMIUM is None:
    pytest.skip(SKIP_REASON)
  folder = tempfile.mkdtemp(prefix="robowriter-chromium-")
  profile = os.path.join(folder, "profile")
  socket = None
  with open(os.path.join(folder, "stderr.log"), "wb") as log:
    process = subprocess.Popen([CHROMIUM, *_FLAGS, f"--user-data-dir={profile}", "about:blank"],
                               stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                               start_new_session=True)
  try:
    deadline = time.monotonic() + timeout_s
    socket = websocket.create_connection(_browser_url(process, profile, deadline),
                                         timeout=timeout_s, suppress_origin=True)
    browser = Page(socket, None, timeout_s)
    target = browser.send("Target.createTarget", url="about:blank")["targetId"]
    session = browser.send("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
    page = Page(socket, session, timeout_s)
    for domain in ("Page", "Runtime", "Log"):
      page.send(f"{domain}.enable")
    page.send("Emulation.setDeviceMetricsOverride", width=width_px, height=height_px,
              deviceScaleFactor=1, mobile=False)
    page.navigate(url)
    yield page
  finally:
    if socket is not None:
      socket.close()
    _stop(process)
    shutil.rmtree(folder, ignore_errors=True)
