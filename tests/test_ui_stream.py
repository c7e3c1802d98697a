import asyncio
import base64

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
    assert "__scFrames" in stream.camera_js()
