"""The page's direct camera stream over real HTTP: a local uvicorn server with the route on a FastAPI app, read
with urllib. A tab's token gets its frames, length-prefixed, while they come; an unknown token gets 404; the
stream ends when the tab closes, and the tab counts as read only while it is open."""

from __future__ import annotations

import threading
import time
import urllib.error
import urllib.request

import pytest
from ui_fakes import FakeStreamer, FakeWorld
from ui_server import free_port

from skillcomposer.ui.camera_route import add_camera_route
from skillcomposer.ui.stream import StreamLinks


class Tab:
    def __init__(self) -> None:
        self.streamer = FakeStreamer(FakeWorld())
        self.closed = False


class Page:
    """What the route asks of the page's App: its links and a tab by key."""

    def __init__(self) -> None:
        self.stream_links = StreamLinks()
        self.tabs = {"tab-a": Tab()}

    def user(self, key: str) -> Tab:
        return self.tabs[key]


@pytest.fixture(scope="module")
def served():
    import uvicorn
    from fastapi import FastAPI

    page, api = Page(), FastAPI()
    add_camera_route(api, page)
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(api, host="127.0.0.1", port=port, log_level="warning"))
    t = threading.Thread(target=server.run, daemon=True)
    t.start()
    deadline = time.monotonic() + 60
    while not server.started:
        assert time.monotonic() < deadline, "uvicorn did not start"
        time.sleep(0.05)
    yield page, f"http://127.0.0.1:{port}"
    server.should_exit = True
    t.join(10)


def read_frame(resp) -> bytes:
    n = int.from_bytes(resp.read(4), "big")
    return resp.read(n)


def test_a_tabs_link_streams_its_frames_until_the_tab_closes(served):
    page, base = served
    tab = page.tabs["tab-a"]
    path = page.stream_links.issue("tab-a")
    with urllib.request.urlopen(base + path, timeout=30) as resp:
        assert resp.headers["Cache-Control"] == "no-store"
        first = read_frame(resp)
        assert first == tab.streamer.latest_jpeg() and page.stream_links.is_read("tab-a")
        tab.streamer.publish(b"\xff\xd8second")
        assert read_frame(resp) == b"\xff\xd8second"
        tab.closed = True
        assert resp.read() == b""  # the stream ends with the tab
    deadline = time.monotonic() + 10
    while page.stream_links.is_read("tab-a"):
        assert time.monotonic() < deadline, "the tab still counts as read after its stream ended"
        time.sleep(0.02)


def test_an_unknown_or_dropped_token_is_not_found(served):
    page, base = served
    with pytest.raises(urllib.error.HTTPError) as e:
        urllib.request.urlopen(base + StreamLinks.PATH + "not-a-token", timeout=30)
    assert e.value.code == 404
    path = page.stream_links.issue("tab-a")
    page.stream_links.drop("tab-a")
    with pytest.raises(urllib.error.HTTPError) as e:
        urllib.request.urlopen(base + path, timeout=30)
    assert e.value.code == 404
