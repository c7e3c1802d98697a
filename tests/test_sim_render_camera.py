"""OrbitCamera and the preset views (pure: no GL); a scene camera turned into an orbit camera is tested with a
real renderer in test_sim_render.py."""

from __future__ import annotations

import pytest

from skillcomposer.sim import render_camera as C


def test_orbit_wraps_azimuth_and_clamps_elevation():
    cam = C.OrbitCamera(azimuth=350.0, elevation=-80.0)
    moved = cam.orbit(20.0, -30.0)
    assert moved.azimuth == pytest.approx(10.0)
    assert moved.elevation == pytest.approx(-89.9)
    assert cam.azimuth == 350.0  # immutable


def test_zoom_divides_distance_and_rejects_nonsense():
    cam = C.OrbitCamera(distance=2.0)
    assert cam.zoom(2.0).distance == pytest.approx(1.0)
    assert cam.zoom(1e6).distance == C.OrbitCamera.MIN_DISTANCE
    with pytest.raises(ValueError):
        cam.zoom(0)


def test_user_view_sits_on_the_users_side():
    # azimuth 90 looks along +y, so the camera is at -y (the user's side of the table).
    x, y, z = C.OrbitCamera(90.0, 0.0, 2.0, (0.0, 0.0, 1.0)).position()
    assert (x, y, z) == pytest.approx((0.0, -2.0, 1.0))
    assert C.preset("user").position()[1] < 0 and C.preset("side").position()[0] > 0


def test_unknown_preset():
    with pytest.raises(ValueError, match="front"):
        C.preset("diagonal")
