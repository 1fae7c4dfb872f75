"""A headless Chromium to look at a report the way a reader does: load it, dump the DOM, save a
screenshot, and ask the browser whether each image decoded.

The binary is ``$PODSIM_CHROMIUM`` when set, else the first of ``chromium``,
``chromium-browser``, ``google-chrome`` on the PATH (Debian's package is ``chromium``). Each
call runs a fresh browser with a throw-away profile and no network services (the flags in
:data:`FLAGS`), in its own process group, so a hung browser and its helpers are killed at the
timeout and the caller gets a :class:`BrowserError` that says what happened.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome")
ENV_VAR = "PODSIM_CHROMIUM"
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars")
#: Virtual time the page gets to run its load handlers before the DOM is dumped [ms].
VIRTUAL_TIME_MS = 5000
MAX_SCREENSHOT_HEIGHT = 30000  # [px]

#: Injected into a probe copy of the page (never into the report itself): after load, each
#: image is drawn onto a canvas (which forces a full decode) and its size and the share of
#: opaque pixels are written into the DOM as attributes, with the page height. (Chromium's
#: ``img.decode()`` does not settle for images below the fold in headless mode.)
_PROBE = """<script>window.addEventListener('load', function () {
  var root = document.documentElement;
  root.setAttribute('data-probe-height', String(root.scrollHeight));
  Array.prototype.forEach.call(document.images, function (im) {
    var w = im.naturalWidth, h = im.naturalHeight, status = 'failed', opaque = 0;
    if (!im.complete) { status = 'pending'; }
    else if (w > 0 && h > 0) {
      try {
        var c = document.createElement('canvas'); c.width = w; c.height = h;
        var g = c.getContext('2d'); g.drawImage(im, 0, 0);
        var px = g.getImageData(0, 0, w, h).data, n = 0;
        for (var i = 3; i < px.length; i += 4) { if (px[i] === 255) { n += 1; } }
        opaque = n / (w * h); status = 'decoded';
      } catch (err) { status = 'failed'; }
    }
    im.setAttribute('data-probe', status + ' ' + w + ' ' + h + ' ' + opaque);
  });
  root.setAttribute('data-probe-done', '1');
});</script>"""


class BrowserError(RuntimeError):
    """No usable browser, or the browser failed, timed out or wrote nothing."""


@dataclass(frozen=True)
class ImageProbe:
    """One ``<img>`` as the browser saw it: ``status`` is "decoded", "failed" or "pending";
    ``opaque`` the share of its pixels with full alpha once drawn (1 for a complete opaque
    figure, less when the data ended early)."""

    src_scheme: str  # "data:image/png" for an embedded PNG, else the start of the src
    status: str
    natural_width: int
    natural_height: int
    opaque: float
    width_attr: str | None
    height_attr: str | None


@dataclass(frozen=True)
class Probe:
    images: list[ImageProbe]
    page_height: int
    done: bool  # the probe ran (the page fired its load event)


def find_chromium(environ: Mapping[str, str] | None = None) -> str | None:
    """The browser to use, or None when there is none.

    Raises
    ------
    BrowserError
        If ``PODSIM_CHROMIUM`` is set but names no executable.
    """
    env = os.environ if environ is None else environ
    given = env.get(ENV_VAR)
    if given:
        found = shutil.which(given)
        if found is None:
            raise BrowserError(f"{ENV_VAR}={given!r} is not an executable file or command")
        return found
    for name in CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


def _binary(binary: str | None) -> str:
    found = binary or find_chromium()
    if found is None:
        raise BrowserError(f"no Chromium found: install Debian's 'chromium' (apt-get install "
                           f"chromium) or set {ENV_VAR} to the browser's path")
    return found


def _run(binary: str | None, args: Sequence[str], page: Path, timeout: float) -> str:
    """Run the browser on ``page`` with ``args``; its stdout. At the timeout the browser's own
    process group (it leads it, still unreaped, so the id cannot have been reused) is killed."""
    exe = _binary(binary)
    if not Path(page).is_file():
        raise BrowserError(f"no such page: {page}")
    with tempfile.TemporaryDirectory(prefix="podsim-chromium-") as profile:
        cmd = [exe, *FLAGS, f"--user-data-dir={profile}", *args, Path(page).resolve().as_uri()]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                start_new_session=True)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, err = proc.communicate()
            raise BrowserError(f"{Path(exe).name} did not finish within {timeout:g} s on "
                               f"{page}; last output: {_tail(err)}") from None
    if proc.returncode != 0:
        raise BrowserError(f"{Path(exe).name} exited with code {proc.returncode} on {page}: "
                           f"{_tail(err)}")
    return out


def _tail(text: str, lines: int = 5) -> str:
    useful = [ln for ln in text.splitlines() if "dbus" not in ln.lower() and ln.strip()]
    return " | ".join(useful[-lines:]) or "(nothing on stderr)"


def dump_dom(page: Path, *, binary: str | None = None, timeout: float = 60.0) -> str:
    """The page's DOM serialised by the browser after it has loaded."""
    return _run(binary, [f"--virtual-time-budget={VIRTUAL_TIME_MS}", "--dump-dom"], page,
                timeout)


def probe(page: Path, *, binary: str | None = None, timeout: float = 60.0) -> Probe:
    """Load a copy of ``page`` with a small probe script and report, per ``<img>``, whether the
    browser decoded it, at what size and how much of it is opaque, and the page height. The
    page itself is not changed."""
    text = Path(page).read_text(encoding="utf-8")
    cut = text.rfind("</body>")
    probed = text[:cut] + _PROBE + text[cut:] if cut >= 0 else text + _PROBE
    with tempfile.TemporaryDirectory(prefix="podsim-probe-") as tmp:
        copy = Path(tmp) / Path(page).name
        copy.write_text(probed, encoding="utf-8")
        dom = dump_dom(copy, binary=binary, timeout=timeout)
    parser = _ImageParser()
    parser.feed(dom)
    return Probe(parser.images, parser.page_height, parser.done)


def screenshot(page: Path, out: Path, *, width: int = 1400, height: int | None = None,
               binary: str | None = None, timeout: float = 60.0) -> Path:
    """Save a PNG screenshot of ``page`` to ``out``; ``height`` None takes the whole page
    (measured by :func:`probe`, at most :data:`MAX_SCREENSHOT_HEIGHT`)."""
    if height is None:
        measured = probe(page, binary=binary, timeout=timeout).page_height
        height = min(max(measured, 600), MAX_SCREENSHOT_HEIGHT)
    out = Path(out).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    out.unlink(missing_ok=True)
    _run(binary, [f"--screenshot={out}", f"--window-size={width},{height}"], page, timeout)
    if not out.is_file() or out.stat().st_size == 0:
        raise BrowserError(f"the browser wrote no screenshot to {out}")
    return out


class _ImageParser(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.images: list[ImageProbe] = []
        self.page_height = 0
        self.done = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "html":
            self.page_height = int(a.get("data-probe-height") or 0)
            self.done = a.get("data-probe-done") == "1"
        elif tag == "img":
            src = a.get("src") or ""
            scheme = src.split(";", 1)[0] if src.startswith("data:") else src[:40]
            status, w, h, opaque = ((a.get("data-probe") or "pending") + " 0 0 0").split()[:4]
            self.images.append(ImageProbe(scheme, status, int(w), int(h), float(opaque),
                                          a.get("width"), a.get("height")))
