import asyncio
import base64
import contextlib

import pytest
from ui_fakes import FakeStreamer, FakeWorld

from skillcomposer.ui import stream


def test_data_uri_round_trips_and_placeholder():
    uri = stream.data_uri(b"\xff\xd8abc")
    assert base64.b64decode(uri.split(",", 1)[1]) == b"\xff\xd8abc"
    assert stream.data_uri(None) == stream.PLACEHOLDER


def test_frames_yields_only_new_frames_and_follows_a_new_source():
    a, b = FakeStreamer(FakeWorld()), FakeStreamer(FakeWorld())
    b.publish(b"other world")
    current = [a]
    alive = [True]
    seen = []

    async def consume():
        gen = stream.frames(lambda: current[0], lambda: alive[0], poll=0.001)
        seen.append(await gen.__anext__())  # frame 1 of a
        a.publish(b"second")
        seen.append(await gen.__anext__())
        current[0] = b  # a reset made a new streamer whose count restarts
        seen.append(await gen.__anext__())
        alive[0] = False
        rest = [x async for x in gen]
        return rest

    rest = asyncio.run(consume())
    assert len(seen) == 3 and len(set(seen)) == 3 and rest == []
    assert base64.b64decode(seen[1].split(",", 1)[1]) == b"second"


def test_message_uri_is_an_svg_with_the_text_escaped():
    uri = stream.message_uri('no GL <backend> "here"')
    assert uri.startswith("data:image/svg+xml") and '"' not in uri and "<backend>" not in uri


def test_template_keeps_one_img_and_js_counts_loads():
    assert stream.TEMPLATE.count("<img") == 1 and "${value}" in stream.TEMPLATE
    assert stream.TEMPLATE.count('<canvas class="sc-camcanvas" width="640" height="480" hidden') == 1
    assert "__scFrames" in stream.camera_js()


def test_dropped_frames_counts_gaps_and_unrendered_ticks():
    drawn = [{"n": 10, "m": 3}, {"n": 11, "m": 3}, {"n": 14, "m": 5}, {"n": 15, "m": 7}]
    r = stream.dropped_frames(drawn)
    # 6 frames rendered (10..15), 4 drawn, and 4 ticks the server could not render: 6 of 10 owed were lost
    assert r == {"drawn": 4, "rendered": 6, "not_drawn": 2, "not_rendered": 4, "dropped_rate": 0.6}
    assert stream.dropped_frames([{"n": 1, "m": 0}, {"n": 2, "m": 0}])["dropped_rate"] == 0.0
    assert stream.dropped_frames([])["drawn"] == 0


def test_dropped_frames_refuses_tags_from_two_streams():
    with pytest.raises(ValueError, match="one stream"):
        stream.dropped_frames([{"n": 50, "m": 0}, {"n": 2, "m": 0}])


def test_camera_js_reads_the_frame_tag_the_renderer_writes():
    js = stream.camera_js()
    assert "__scFrameInfo" in js and "0xfe" in js and "sc n=" in js


def test_jpegs_and_the_length_prefixed_frames_of_the_direct_stream():
    a = FakeStreamer(FakeWorld())
    a.publish(b"\xff\xd8one")
    alive = [True]

    async def consume():
        gen = stream.jpegs(lambda: a, lambda: alive[0], poll=0.001)
        first = await gen.__anext__()
        alive[0] = False
        return first, [x async for x in gen]

    first, rest = asyncio.run(consume())
    assert first == b"\xff\xd8one" and rest == []
    framed = stream.length_prefixed(first)
    assert int.from_bytes(framed[:4], "big") == len(first) and framed[4:] == first


def test_stream_links_are_secret_per_tab_and_forgotten_on_close():
    links = stream.StreamLinks()
    a1, a2, b = links.issue("tab-a"), links.issue("tab-a"), links.issue("tab-b")
    assert len({a1, a2, b}) == 3 and all(p.startswith(stream.StreamLinks.PATH) for p in (a1, a2, b))
    token = a1.rsplit("/", 1)[1]
    assert len(token) >= 20 and links.key(token) == "tab-a" and links.key("guess") is None
    assert not links.is_read("tab-a")
    links.reading("tab-a", +1)
    assert links.is_read("tab-a") and not links.is_read("tab-b")
    links.reading("tab-a", -1)
    assert not links.is_read("tab-a")
    links.drop("tab-a")
    assert links.key(token) is None and links.key(b.rsplit("/", 1)[1]) == "tab-b"


def test_the_link_rides_in_the_placeholders_fragment():
    uri = stream.link_uri("/sc-camera/abc")
    assert uri.startswith(stream.PLACEHOLDER) and uri.endswith("#sc-stream=/sc-camera/abc")
    assert "#" not in stream.PLACEHOLDER  # the only fragment is the link
    js = stream.camera_js()
    assert "#sc-stream=" in js and "fetch(" in js and "ImageDecoder" in js and "canvas.sc-camcanvas" in js


def test_a_tab_served_another_way_is_asked_again_rarely():
    # While the tab reads its direct stream, current() is None: the generator must not spin at the frame poll.
    asked, alive = [], [True]

    def current():
        asked.append(1)

    async def run():
        gen = stream.jpegs(current, lambda: alive[0], poll=0.001)
        task = asyncio.ensure_future(gen.__anext__())
        await asyncio.sleep(0.35)
        alive[0] = False
        with contextlib.suppress(StopAsyncIteration):
            await task

    asyncio.run(run())
    assert 1 <= len(asked) <= 0.35 / stream.UNSERVED_POLL_SECONDS + 2  # a sleep may run long, never short
