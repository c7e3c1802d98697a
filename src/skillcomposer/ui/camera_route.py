"""The page's direct camera stream: GET /sc-camera/<token> answers with the tab's frames as they are drawn,
each a 4-byte length and a JPEG (ui/stream.py), read by assets/camera.js with fetch() and shown from a blob URL.

It is an extra route on the FastAPI app Gradio serves the page from. The token is the capability: it is made
per tab, handed to that tab only over its own (signed-in, when --auth is on) Gradio event stream, and forgotten
when the tab closes; an unknown token gets 404.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from typing import Any

from . import stream

NO_STORE = {"Cache-Control": "no-store", "X-Accel-Buffering": "no"}


def add_camera_route(server_app: Any, app: Any) -> None:
    """Register the route on Gradio's FastAPI app (`demo.server_app` after launch); `app` is the page's App."""
    from fastapi import HTTPException
    from fastapi.responses import StreamingResponse

    async def camera(token: str) -> StreamingResponse:
        key = app.stream_links.key(token)
        if key is None:
            raise HTTPException(status_code=404, detail="unknown or closed camera stream")
        user = app.user(key)
        return StreamingResponse(_body(app.stream_links, key, user), media_type="application/octet-stream",
                                 headers=NO_STORE)

    server_app.add_api_route(stream.StreamLinks.PATH + "{token}", camera, methods=["GET"])


async def _body(links: stream.StreamLinks, key: str, user: Any) -> AsyncIterator[bytes]:
    links.reading(key, +1)
    try:
        async for jpeg in stream.jpegs(lambda: user.streamer, lambda: not user.closed):
            yield stream.length_prefixed(jpeg)
    finally:
        links.reading(key, -1)
