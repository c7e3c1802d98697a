"""JPEG frames for the page's camera: the tag in a COM segment right after SOI reads back, in Pillow too."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from skillcomposer.ui.jpeg import encode_jpeg, jpeg_comment


def picture() -> np.ndarray:
    """A 160x120 gradient with a square: something with edges for the encoder to keep."""
    img = np.zeros((120, 160, 3), np.uint8)
    img[..., 0] = np.linspace(0, 255, 160, dtype=np.uint8)[None, :]
    img[30:90, 50:110, 1] = 200
    return img


def test_jpeg_encoding_round_trips():
    jpeg = encode_jpeg(picture())
    assert Image.open(io.BytesIO(jpeg)).size == (160, 120)
    assert jpeg_comment(jpeg) is None
    tagged = encode_jpeg(picture(), comment="sc n=7 m=0 d=full")
    assert jpeg_comment(tagged) == "sc n=7 m=0 d=full"
    decoded = Image.open(io.BytesIO(tagged))
    assert decoded.size == (160, 120) and decoded.info.get("comment") == b"sc n=7 m=0 d=full"
    back = np.asarray(decoded.convert("RGB"), dtype=int)
    assert np.abs(back - picture()).mean() < 8  # the picture itself survives the encoding
    with pytest.raises(ValueError, match="250"):
        encode_jpeg(picture(), comment="x" * 300)
