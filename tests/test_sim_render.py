"""Renderer on the real objects scene, with real EGL/OSMesa rendering (the streamer: test_ui_streamer.py)."""

from __future__ import annotations

import os
import threading

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported; CI sets it too

import mujoco
import numpy as np
import pytest

from skillcomposer.sim import render as R

TINY = """
<mujoco><worldbody><geom type="box" size="0.1 0.1 0.1"/></worldbody></mujoco>
"""


def teleport(world, name: str, dx: float, dy: float = 0.0, dz: float = 0.0) -> None:
    """Move an object's free joint directly (a body moving between two frames, without a program)."""
    with world.lock:
        body = world.model.body(name)
        adr = int(world.model.jnt_qposadr[body.jntadr[0]])
        world.data.qpos[adr:adr + 3] += (dx, dy, dz)
        mujoco.mj_forward(world.model, world.data)


@pytest.fixture(scope="module")
def shared_renderer(objects_world):
    # One GL context for the module: making one uploads the Panda's meshes, the slow part on llvmpipe.
    with R.Renderer(objects_world, width=160, height=120) as r:
        yield r


@pytest.fixture
def renderer(world, shared_renderer):
    return shared_renderer


def differs(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of pixels that changed."""
    return float(np.mean(np.any(a != b, axis=-1)))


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


def test_coarse_detail_lies_between_reduced_and_the_collision_shapes(world, renderer):
    from skillcomposer.sim import meshlod

    m = world.model
    assert meshlod.face_count(meshlod.reduced_model(m, R.COARSE_CELL_M)) < 0.6 * meshlod.face_count(
        meshlod.reduced_model(m, R.REDUCED_CELL_M))
    with R.Renderer(world, width=160, height=120, detail="coarse") as coarse, \
            R.Renderer(world, width=160, height=120, detail="fast") as fast:
        full, rough, fastest = renderer.render("main"), coarse.render("main"), fast.render("main")
    clear = lambda a, b: float(np.mean(np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > 40))
    assert 0.0 < differs(full, rough) and clear(full, rough) < 0.5 * clear(full, fastest)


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


def test_a_second_reduced_copy_reuses_the_clustering_and_equals_a_fresh_one(world):
    from skillcomposer.sim import meshlod

    m, cell = world.model, R.COARSE_CELL_M * 1.25  # a cell no other test clusters with
    first = meshlod.reduced_model(m, cell)
    assert any(key[1] == cell for key in meshlod._CLUSTERED)  # kept after the first time
    again = meshlod.reduced_model(m, cell)
    assert np.array_equal(again.mesh_facenum, first.mesh_facenum) and np.array_equal(again.mesh_face, first.mesh_face)
    mid = meshlod.visual_mesh_ids(m)[0]
    va, nv, fa, nf = (int(a[mid]) for a in (m.mesh_vertadr, m.mesh_vertnum, m.mesh_faceadr, m.mesh_facenum))
    kept, faces = meshlod.cluster_faces(m.mesh_vert[va:va + nv], m.mesh_face[fa:fa + nf], cell)
    assert np.array_equal(again.mesh_face[fa:fa + len(kept)], faces) and again.mesh_facenum[mid] == len(kept)


def test_switching_detail_in_place_draws_what_a_new_renderer_of_that_detail_draws(world):
    fresh = {}
    for detail in R.DETAILS:
        with R.Renderer(world, width=160, height=120, detail=detail) as r:
            fresh[detail] = r.render("main")
    with R.Renderer(world, width=160, height=120, detail="full") as r:
        for detail in ("coarse", "fast", "reduced", "full", "fast", "coarse"):
            r.set_detail(detail)
            assert r.detail == detail and np.array_equal(r.render("main"), fresh[detail]), detail
        with pytest.raises(ValueError, match="detail"):
            r.set_detail("ultra")
    assert len({fresh[d].tobytes() for d in R.DETAILS}) == len(R.DETAILS)  # the details do differ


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


def test_a_replaced_model_is_refused_not_read(objects_world):
    class Swappable:
        model = objects_world.model
        data = objects_world.data
        lock = objects_world.lock

    w = Swappable()
    with R.Renderer(w, width=64, height=48) as r:
        w.model = mujoco.MjModel.from_xml_string(TINY)
        w.data = mujoco.MjData(w.model)
        with pytest.raises(R.RenderError, match="replaced"):
            r.render("main")


def test_the_split_modules_names_stay_importable_from_render():
    from skillcomposer.sim import render_camera, render_gl

    assert R.OrbitCamera is render_camera.OrbitCamera and R.preset is render_camera.preset
    assert R.RenderError is render_gl.RenderError and R.select_gl_backend is render_gl.select_gl_backend
