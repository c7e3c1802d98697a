"""The live camera in the page: the latest JPEG of a session's FrameStreamer, pushed into a gr.HTML as a data URI,
or (once the page opens its link, see StreamLinks) sent as bytes by the direct stream of ui/camera_route.py.

Measured with Gradio 6.33 and headless Chromium on 2 cores: an async generator yielding a base64 JPEG into
gr.HTML draws 40-50 fps at low CPU, where gr.Image re-encodes to webp (15 fps) and writes every frame to the
cache. The generator runs on the event loop (no worker thread per viewer) and only yields when the streamer has
a new frame, so an idle arm costs nothing. The HTML component diffs the template, so the same <img> element
gets a new src each frame: no flicker, and the page counts `load` events to show the fps it actually draws.
"""

from __future__ import annotations

import asyncio
import base64
import secrets
import threading
from collections.abc import AsyncIterator, Callable
from importlib import resources
from typing import Protocol

POLL_SECONDS = 0.008  # how often the generator looks for a new frame: a third of a frame at 40 fps
# How often it asks again while there is nothing to send (the tab reads its direct stream instead): the way back
# to Gradio's stream, when that one ends, is this much slower; every open tab no longer wakes 125 times a second.
UNSERVED_POLL_SECONDS = 0.1
PLACEHOLDER = ("data:image/svg+xml;utf8,<svg xmlns='http://www.w3.org/2000/svg' width='640' height='480'>"
               "<rect width='100%25' height='100%25' fill='%23223'/></svg>")
# The <img> shows Gradio's data URIs; the canvas over it, the direct stream's frames (assets/camera.js).
TEMPLATE = ('<div class="sc-cam"><img class="sc-camimg" alt="live camera view of the robot" width="640" '
            'height="480" src="${value}"><canvas class="sc-camcanvas" width="640" height="480" hidden '
            'aria-label="live camera view of the robot"></canvas><div class="sc-fps"></div></div>')


class FrameSource(Protocol):
    @property
    def frame_count(self) -> int: ...

    def latest_jpeg(self) -> bytes | None: ...


def data_uri(jpeg: bytes | None) -> str:
    if not jpeg:
        return PLACEHOLDER
    return "data:image/jpeg;base64," + base64.b64encode(jpeg).decode("ascii")


async def jpegs(current: Callable[[], FrameSource | None], alive: Callable[[], bool],
                poll: float = POLL_SECONDS) -> AsyncIterator[bytes]:
    """Yield the JPEG each time the current source has a new frame, until `alive()` is false.

    `current()` is asked every time, because resetting to another scene replaces the world and its streamer;
    None means nothing to send now (the page is being served another way).
    """
    last: tuple[int, int] | None = None
    while alive():
        source = current()
        if source is not None:
            key = (id(source), source.frame_count)
            if key != last:
                jpeg = source.latest_jpeg()
                if jpeg is not None:
                    last = key
                    yield jpeg
        await asyncio.sleep(poll if source is not None else max(poll, UNSERVED_POLL_SECONDS))


async def frames(current: Callable[[], FrameSource | None], alive: Callable[[], bool],
                 poll: float = POLL_SECONDS) -> AsyncIterator[str]:
    """Each new frame of jpegs() as a data URI (the way through Gradio's own event stream)."""
    async for jpeg in jpegs(current, alive, poll):
        yield data_uri(jpeg)


def length_prefixed(jpeg: bytes) -> bytes:
    """One frame of the page's direct stream: 4 bytes of length (big-endian), then the JPEG."""
    return len(jpeg).to_bytes(4, "big") + jpeg


class StreamLinks:
    """Secret per-tab links to the direct camera stream (ui/camera_route.py), handed to a tab through its own
    Gradio event stream. While a tab's link is being read, its Gradio stream sends no frames: the page gets
    each frame once, as bytes, not as base64 inside Gradio's JSON messages (which cost Chromium more per frame
    than drawing the scene costs the server, benchmarks/browser_stream.py). A client that never opens the link
    (Gradio's Python client, say) keeps getting data URIs."""

    PATH = "/sc-camera/"

    def __init__(self) -> None:
        self._keys: dict[str, str] = {}  # token -> tab key
        self._open: dict[str, int] = {}  # tab key -> readers of its link now
        self._lock = threading.Lock()

    def issue(self, key: str) -> str:
        """A new link for the tab `key` (its path, with the token in it)."""
        token = secrets.token_urlsafe(18)
        with self._lock:
            self._keys[token] = key
        return self.PATH + token

    def key(self, token: str) -> str | None:
        with self._lock:
            return self._keys.get(token)

    def reading(self, key: str, delta: int) -> None:
        with self._lock:
            self._open[key] = self._open.get(key, 0) + delta

    def is_read(self, key: str) -> bool:
        with self._lock:
            return self._open.get(key, 0) > 0

    def drop(self, key: str) -> None:
        """Forget a closed tab's links."""
        with self._lock:
            self._keys = {t: k for t, k in self._keys.items() if k != key}
            self._open.pop(key, None)


def link_uri(path: str) -> str:
    """The placeholder picture, carrying the tab's direct-stream path in its fragment for camera.js."""
    return PLACEHOLDER + "#sc-stream=" + path


def dropped_frames(drawn: list[dict]) -> dict[str, float]:
    """What a page missed, from the tags ({n, m, ...}, see camera.js) of the frames it drew, oldest first.

    Between the first and the last frame drawn the server rendered last.n - first.n + 1 frames (the page drew
    `drawn` of them) and could not render last.m - first.m ticks while the world kept changing; the dropped
    rate counts both against all the frames the stream owed the page.
    """
    if not drawn:
        return {"drawn": 0, "rendered": 0, "not_drawn": 0, "not_rendered": 0, "dropped_rate": 0.0}
    first, last = drawn[0], drawn[-1]
    if last["n"] < first["n"] or last["m"] < first["m"]:
        raise ValueError("frame tags must come from one stream, oldest first (a new scene restarts the count)")
    rendered = last["n"] - first["n"] + 1
    not_drawn = max(0, rendered - len({d["n"] for d in drawn}))
    not_rendered = last["m"] - first["m"]
    owed = rendered + not_rendered
    return {"drawn": len(drawn), "rendered": rendered, "not_drawn": not_drawn, "not_rendered": not_rendered,
            "dropped_rate": (not_drawn + not_rendered) / owed}


def camera_js() -> str:
    """The js_on_load of the camera: counts drawn frames and shows the fps over the image."""
    return resources.files("skillcomposer.ui").joinpath("assets/camera.js").read_text(encoding="utf-8")


def message_uri(text: str) -> str:
    """An image-sized SVG saying `text`, shown where the camera would be (e.g. why it could not start)."""
    from html import escape
    from urllib.parse import quote

    lines = [text[i:i + 70] for i in range(0, min(len(text), 420), 70)]
    tspans = "".join(f'<tspan x="20" dy="28">{escape(line)}</tspan>' for line in lines)
    svg = ("<svg xmlns='http://www.w3.org/2000/svg' width='640' height='480'><rect width='100%' height='100%' "
           f"fill='#223'/><text x='20' y='60' fill='#fdd' font-family='sans-serif' font-size='18'>{tspans}"
           "</text></svg>")
    return "data:image/svg+xml;utf8," + quote(svg)
