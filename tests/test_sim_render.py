"""Renderer, OrbitCamera and FrameStreamer on the real objects scene, with real EGL/OSMesa rendering."""

from __future__ import annotations

import io
import os
import threading

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported; CI sets it too

import mujoco
import numpy as np
import pytest
from PIL import Image

from skillcomposer.sim import render as R
from skillcomposer.sim.world import World

TINY = """
<mujoco><worldbody><geom type="box" size="0.1 0.1 0.1"/></worldbody></mujoco>
"""


@pytest.fixture(scope="module")
def scene_world():
    return World("objects")


@pytest.fixture
def world(scene_world):
    """The objects scene, put back as it was after each test."""
    snap = scene_world.snapshot()
    yield scene_world
    scene_world.restore(snap)


def teleport(world, name: str, dx: float, dy: float = 0.0, dz: float = 0.0) -> None:
    """Move an object's free joint directly (a body moving between two frames, without a program)."""
    with world.lock:
        body = world.model.body(name)
        adr = int(world.model.jnt_qposadr[body.jntadr[0]])
        world.data.qpos[adr:adr + 3] += (dx, dy, dz)
        mujoco.mj_forward(world.model, world.data)


@pytest.fixture(scope="module")
def shared_renderer(scene_world):
    # One GL context for the module: making one uploads the Panda's meshes, the slow part on llvmpipe.
    with R.Renderer(scene_world, width=160, height=120) as r:
        yield r


@pytest.fixture
def renderer(world, shared_renderer):
    return shared_renderer


def differs(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of pixels that changed."""
    return float(np.mean(np.any(a != b, axis=-1)))


# ------------------------------------------------------------------- OrbitCamera (pure)


def test_orbit_wraps_azimuth_and_clamps_elevation():
    cam = R.OrbitCamera(azimuth=350.0, elevation=-80.0)
    moved = cam.orbit(20.0, -30.0)
    assert moved.azimuth == pytest.approx(10.0)
    assert moved.elevation == pytest.approx(-89.9)
    assert cam.azimuth == 350.0  # immutable


def test_zoom_divides_distance_and_rejects_nonsense():
    cam = R.OrbitCamera(distance=2.0)
    assert cam.zoom(2.0).distance == pytest.approx(1.0)
    assert cam.zoom(1e6).distance == R.OrbitCamera.MIN_DISTANCE
    with pytest.raises(ValueError):
        cam.zoom(0)


def test_user_view_sits_on_the_users_side():
    # azimuth 90 looks along +y, so the camera is at -y (the user's side of the table).
    x, y, z = R.OrbitCamera(90.0, 0.0, 2.0, (0.0, 0.0, 1.0)).position()
    assert (x, y, z) == pytest.approx((0.0, -2.0, 1.0))
    assert R.preset("user").position()[1] < 0 and R.preset("side").position()[0] > 0


def test_unknown_preset():
    with pytest.raises(ValueError, match="front"):
        R.preset("diagonal")


# ------------------------------------------------------------------- Renderer


def test_render_named_camera_shape_and_content(renderer):
    img = renderer.render("main")
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5  # not a blank frame
    assert renderer.backend in ("egl", "osmesa")
    assert renderer.camera_names == ["main", "side", "top"]


def test_pixels_change_when_the_camera_orbits(renderer):
    cam = renderer.default_view("front")
    a = renderer.render(cam)
    b = renderer.render(cam.orbit(30.0, 0.0))
    assert differs(a, b) > 0.05
    assert differs(a, renderer.render(cam)) == 0.0  # same camera, same state: same picture


def test_pixels_change_when_a_body_moves(world, renderer):
    a = renderer.render("top")
    teleport(world, "Cube1", 0.15)
    b = renderer.render("top")
    assert 0.0 < differs(a, b) < 0.3


def test_presets_and_orbit_cameras_render(renderer):
    images = [renderer.render(name) for name in ("front", "user")]  # the scene defines top and side itself
    images.append(renderer.render(renderer.default_view("top")))
    assert all(i.shape == (120, 160, 3) for i in images)
    assert differs(images[0], images[1]) > 0.05 and differs(images[0], images[2]) > 0.05


def test_orbit_from_model_camera_sees_what_the_camera_sees(world, renderer):
    cam = R.orbit_from_model_camera(world.model, world.data, "main")
    assert cam.azimuth == pytest.approx(90.0) and cam.elevation < 0
    assert differs(renderer.render("main"), renderer.render(cam)) < 0.02


def test_fast_detail_draws_the_robot_from_its_collision_shapes(world, renderer):
    with R.Renderer(world, width=160, height=120, detail="fast") as fast:
        a, b = renderer.render("main"), fast.render("main")
    assert a.shape == b.shape and 0.0 < differs(a, b) < 0.3  # only the robot looks different
    with pytest.raises(ValueError, match="full"):
        R.Renderer(world, detail="ultra")


def test_reduced_detail_draws_the_same_picture_with_fewer_triangles(world, renderer):
    from skillcomposer.sim import meshlod

    m = world.model
    before = (m.mesh_face.copy(), m.mesh_facenum.copy())
    small = meshlod.reduced_model(m, R.REDUCED_CELL_M)
    assert meshlod.face_count(small) < 0.7 * meshlod.face_count(m)
    visual = set(meshlod.visual_mesh_ids(m))
    others = [i for i in range(m.nmesh) if i not in visual]
    assert others and all(small.mesh_facenum[i] == m.mesh_facenum[i] for i in others)  # collision meshes kept
    assert np.array_equal(m.mesh_face, before[0]) and np.array_equal(m.mesh_facenum, before[1])  # world's untouched
    with R.Renderer(world, width=160, height=120, detail="reduced") as reduced, \
            R.Renderer(world, width=160, height=120, detail="fast") as fast:
        full, red, rough = renderer.render("main"), reduced.render("main"), fast.render("main")
    clear = lambda a, b: float(np.mean(np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > 40))
    assert clear(full, red) < 0.25 * clear(full, rough)  # close to full detail, unlike the collision shapes


def test_the_draw_copy_follows_colour_changes_and_leaves_the_world_model_alone(world, renderer):
    m = world.model
    floor_grid = m.geom_size[m.geom_type == mujoco.mjtGeom.mjGEOM_PLANE, 2].copy()
    before = renderer.render("main")
    gid = m.geom("table_top").id
    saved = m.geom_rgba[gid].copy()
    try:
        m.geom_rgba[gid] = (0.0, 0.9, 0.0, 1.0)  # what a "colours changed" notify() is for
        after = renderer.render("main")
    finally:
        m.geom_rgba[gid] = saved
    assert differs(before, after) > 0.05
    assert np.array_equal(m.geom_size[m.geom_type == mujoco.mjtGeom.mjGEOM_PLANE, 2], floor_grid)


def test_cluster_faces_drops_collapsed_and_duplicate_faces():
    from skillcomposer.sim.meshlod import cluster_faces

    verts = np.array([[0, 0, 0], [0.001, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    faces = np.array([[0, 1, 2], [0, 2, 3], [1, 2, 3], [2, 4, 3]])  # face 0 collapses; face 2 becomes face 1
    kept, new = cluster_faces(verts, faces, 0.01)
    assert kept.tolist() == [1, 3] and new.tolist() == [[0, 2, 3], [2, 4, 3]]
    with pytest.raises(ValueError, match="positive"):
        cluster_faces(verts, faces, 0.0)


def test_unknown_camera_names_the_choices(renderer):
    with pytest.raises(R.RenderError, match="main.*top.*front"):
        renderer.render("ceiling")


def test_model_visual_settings_are_left_as_they_were(world):
    vis = world.model.vis
    before = (vis.global_.offwidth, vis.global_.offheight, vis.quality.offsamples)
    with R.Renderer(world, width=vis.global_.offwidth + 8, height=48) as r:
        assert r.render("main").shape == (48, before[0] + 8, 3)  # wider than the model's offscreen buffer
    assert (vis.global_.offwidth, vis.global_.offheight, vis.quality.offsamples) == before


def test_render_from_another_thread_is_refused_clearly(renderer):
    errors: list[Exception] = []

    def use() -> None:
        try:
            renderer.render("main")
        except Exception as e:  # noqa: BLE001 - collected for the assertion in the main thread
            errors.append(e)

    t = threading.Thread(target=use)
    t.start()
    t.join()
    assert len(errors) == 1 and isinstance(errors[0], R.RenderThreadError)
    assert "FrameStreamer" in str(errors[0])
    assert renderer.render("main").shape == (120, 160, 3)  # still fine in its own thread


def test_closed_renderer_says_so(world):
    r = R.Renderer(world, width=64, height=48)
    r.close()
    r.close()  # idempotent
    with pytest.raises(R.RenderError, match="closed"):
        r.render("main")


def test_a_replaced_model_is_refused_not_read(scene_world):
    class Swappable:
        model = scene_world.model
        data = scene_world.data
        lock = scene_world.lock

    w = Swappable()
    with R.Renderer(w, width=64, height=48) as r:
        w.model = mujoco.MjModel.from_xml_string(TINY)
        w.data = mujoco.MjData(w.model)
        with pytest.raises(R.RenderError, match="replaced"):
            r.render("main")


def test_jpeg_encoding_round_trips(renderer):
    jpeg = R.encode_jpeg(renderer.render("main"))
    assert Image.open(io.BytesIO(jpeg)).size == (160, 120)
    assert R.jpeg_comment(jpeg) is None
    tagged = R.encode_jpeg(renderer.render("main"), comment="sc n=7 m=0 d=full")
    assert R.jpeg_comment(tagged) == "sc n=7 m=0 d=full"
    decoded = Image.open(io.BytesIO(tagged))
    assert decoded.size == (160, 120) and decoded.info.get("comment") == b"sc n=7 m=0 d=full"
    with pytest.raises(ValueError, match="250"):
        R.encode_jpeg(renderer.render("main"), comment="x" * 300)


# ------------------------------------------------------------------- FrameStreamer


def jpeg_size(data: bytes) -> tuple[int, int]:
    return Image.open(io.BytesIO(data)).size


def test_streamer_delivers_new_frames_while_the_world_moves(world):
    with R.FrameStreamer(world, "main", fps=50, width=160, height=120) as s:
        n, jpeg = s.wait_for_frame(0, timeout=30)
        assert n >= 1 and jpeg_size(jpeg) == (160, 120)
        counts = [n]
        for _ in range(3):
            teleport(world, "Cube1", 0.02)  # from this (non-render) thread, under world.lock
            n, jpeg = s.wait_for_frame(counts[-1], timeout=30)
            counts.append(n)
        assert counts == sorted(set(counts))  # strictly increasing
        assert s.backend in ("egl", "osmesa")
        assert s.stats()["frames"] == counts[-1]
        assert R.jpeg_comment(jpeg).startswith(f"sc n={counts[-1]} m=")  # the page reads the number from it


def test_streamer_does_not_redraw_an_unchanged_world(world):
    with R.FrameStreamer(world, "main", fps=50, width=64, height=48) as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        assert s.wait_for_frame(n, timeout=0.3)[0] == n
        s.notify()
        assert s.wait_for_frame(n, timeout=30)[0] == n + 1


def test_streamer_camera_controls_make_new_frames(world):
    with R.FrameStreamer(world, "main", fps=50, width=160, height=120) as s:
        n, first = s.wait_for_frame(0, timeout=30)
        s.orbit(40.0, 0.0)
        assert isinstance(s.camera, R.OrbitCamera)
        n, orbited = s.wait_for_frame(n, timeout=30)
        assert orbited != first
        s.zoom(2.0)
        n, _ = s.wait_for_frame(n, timeout=30)
        s.reset_camera()
        assert s.camera == "main"
        n, _ = s.wait_for_frame(n, timeout=30)
        assert n >= 4


def test_streamer_while_a_primitive_runs_in_another_thread(world):
    results = []
    with R.FrameStreamer(world, "main", fps=50, width=64, height=48) as s:
        n0, _ = s.wait_for_frame(0, timeout=30)
        mover = threading.Thread(target=lambda: results.append(world.jog(0.0, 0.0, 0.05)))
        mover.start()
        mover.join()
        n1, _ = s.wait_for_frame(n0, timeout=30)
        assert n1 > n0 and s.error is None
    assert results and results[0].ok, results


def test_streamer_close_stops_the_thread_and_wakes_waiters(world):
    s = R.FrameStreamer(world, "main", fps=50, width=64, height=48)
    s.wait_for_frame(0, timeout=30)
    s.close()
    assert not any(t.name == "FrameStreamer" and t.is_alive() for t in threading.enumerate())
    n = s.frame_count
    assert s.wait_for_frame(n, timeout=30)[0] == n  # returns at once: the streamer is stopped


def test_streamer_follows_a_new_world(world):
    with R.FrameStreamer(world, "main", fps=50, width=64, height=48) as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        other = world.fork()  # its own model copy, so the streamer must make a new renderer
        s.set_world(other)
        n, _ = s.wait_for_frame(n, timeout=30)
        teleport(other, "Cube1", 0.05)  # changes in the new world are what is drawn now
        n2, _ = s.wait_for_frame(n, timeout=30)
        assert n2 > n and s.error is None


def test_auto_detail_steps_down_to_fast_when_drawing_cannot_keep_up(world):
    # A 1 ms frame budget: no llvmpipe draw of this scene fits, so auto must give up full, then reduced detail.
    with R.FrameStreamer(world, "main", fps=1000, width=64, height=48) as s:
        assert s.detail == "full"
        n, _ = s.wait_for_frame(0, timeout=30)
        seen = []
        for _ in range(2 * R.AUTO_WINDOW + 2):
            teleport(world, "Cube1", 0.002)
            n, jpeg = s.wait_for_frame(n, timeout=30)
            seen.append(R.jpeg_comment(jpeg).rsplit("d=", 1)[1])
        assert s.stats()["detail"] == "fast" and s.error is None
        assert sorted(set(seen), key=seen.index) == ["full", "reduced", "fast"]  # in that order, each once


def test_ticks_the_renderer_could_not_serve_while_the_world_moved_are_counted(world):
    # The world changes all the time and a 1 ms period is far shorter than any draw of the Panda's meshes:
    # every frame leaves ticks unserved. An unchanging world leaves none (nothing was asked for).
    stop = threading.Event()

    def mover() -> None:
        while not stop.is_set():
            teleport(world, "Cube1", 1e-5)

    with R.FrameStreamer(world, "main", fps=1000, width=64, height=48, detail="full") as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        still = s.stats()["missed"]
        t = threading.Thread(target=mover, daemon=True)
        t.start()
        try:
            n2, jpeg = s.wait_for_frame(n + 5, timeout=60)
        finally:
            stop.set()
            t.join()
        tagged = int(R.jpeg_comment(jpeg).split("m=")[1].split()[0])
        assert still == 0 and n2 > n + 5 and 0 < tagged <= s.stats()["missed"]
    with R.FrameStreamer(world, "main", fps=1000, width=64, height=48, detail="full") as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        for _ in range(R.AUTO_WINDOW + 1):
            teleport(world, "Cube1", 0.002)
            n, _ = s.wait_for_frame(n, timeout=30)
        assert s.detail == "full"  # asked for explicitly: never changed


def test_streamer_reports_a_renderer_that_cannot_start():
    class Broken:
        model = None
        data = None
        lock = threading.RLock()

    with pytest.raises(R.RenderError):
        R.FrameStreamer(Broken(), fps=10)


def test_streamer_rejects_bad_fps_and_detail(world):
    with pytest.raises(ValueError, match="fps"):
        R.FrameStreamer(world, fps=0)
    with pytest.raises(ValueError, match="auto"):
        R.FrameStreamer(world, detail="ultra")


# ------------------------------------------------------------------- backend selection


def test_backend_is_reported_and_fixed_once_mujoco_is_imported():
    env: dict[str, str] = {}
    backend, why = R.select_gl_backend(env)
    assert backend == R.gl_backend() and "already imported" in why
    assert env == {}


def test_probe_reports_a_backend_that_cannot_work():
    why = R.probe_gl_backend("nonsense")
    assert why is not None and why.startswith("nonsense:")


def test_select_falls_back_to_osmesa_when_egl_cannot_start():
    # A fresh interpreter (the choice must happen before mujoco is imported) where EGL finds no driver.
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    env["__EGL_VENDOR_LIBRARY_FILENAMES"] = "/nonexistent/egl_vendor.json"
    code = ("import os; from skillcomposer.sim.render import select_gl_backend, gl_backend\n"
            "b, why = select_gl_backend(); print(b, os.environ['MUJOCO_GL'], gl_backend()); print(why)\n")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120,
                          check=False)
    assert done.returncode == 0, done.stderr
    first, why = done.stdout.splitlines()[:2]
    assert first == "osmesa osmesa osmesa"
    assert why.startswith("EGL failed")
