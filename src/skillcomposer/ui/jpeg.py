"""JPEG frames for the page's camera: encoding a rendered image, with a tag a page can read back.

The tag rides in a COM segment right after SOI, where a page reads it from the first bytes of the data URI
(assets/camera.js); the stream puts the frame's number, missed ticks and detail there.
"""

from __future__ import annotations

import io

import numpy as np


def encode_jpeg(image: np.ndarray, quality: int = 80, comment: str | None = None) -> bytes:
    """JPEG bytes (Pillow's libjpeg-turbo). `comment` goes in a COM segment right after SOI, where a page can
    read it from the first bytes of the data URI (the stream puts the frame's number there)."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="JPEG", quality=quality)
    jpeg = buf.getvalue()
    if comment is None:
        return jpeg
    text = comment.encode("ascii")
    if len(text) > 250:
        raise ValueError("a JPEG comment for the stream must be at most 250 bytes")
    return jpeg[:2] + b"\xff\xfe" + (len(text) + 2).to_bytes(2, "big") + text + jpeg[2:]


def jpeg_comment(jpeg: bytes) -> str | None:
    """The COM segment encode_jpeg put right after SOI, if any."""
    if len(jpeg) < 6 or jpeg[:4] != b"\xff\xd8\xff\xfe":
        return None
    n = int.from_bytes(jpeg[4:6], "big")
    return jpeg[6:4 + n].decode("ascii", "replace")
