"""Headless rendering of a World: a per-thread `Renderer` drawing it to RGB arrays at one of three details.

Facts this design rests on (measured on the 2-core llvmpipe machines, see benchmarks/render_fps.py):
- An EGL/OSMesa context is current in one thread only, so a Renderer is made, used and closed in one thread.
  Other threads (a UI, an HTTP handler) get frames from the UI's FrameStreamer (ui/streamer.py), which owns its
  Renderer in its own thread and hands out JPEG bytes.
- Shadows, reflections and MSAA cost a factor of 5-10 on llvmpipe; they are off unless asked for.
- mujoco binds its GL backend when first imported, so this module imports it lazily (render_gl.py says why).

The world is anything with `.model` (MjModel), `.data` (MjData) and `.lock` (an RLock held while stepping).
The lock is held only while the scene is copied out of `world.data`, never during drawing or readback.
GL set-up and the render errors are in render_gl.py, cameras in render_camera.py; their names are importable
from here too, where callers have always found them.
"""

from __future__ import annotations

import logging
import math
import threading
from typing import Any, Self

import numpy as np

from . import meshlod
from .detail import settings
from .render_camera import PRESET_NAMES, Camera, OrbitCamera, as_orbit, orbit_from_model_camera, preset
from .render_gl import RenderError, RenderThreadError, Vec3, gl_backend, probe_gl_backend, select_gl_backend

__all__ = ["AUTO_WINDOW", "CELLS", "COARSE_CELL_M", "DETAILS", "PRESET_NAMES", "REDUCED_CELL_M", "Camera", "OrbitCamera", "RenderError",
           "RenderThreadError", "Renderer", "as_orbit", "gl_backend", "orbit_from_model_camera", "preset",
           "probe_gl_backend", "select_gl_backend"]

log = logging.getLogger(__name__)

# full: menagerie's visual meshes as shipped; reduced: the same meshes clustered on a REDUCED_CELL_M grid (about
# half the triangles, the same picture to within a few pixels); coarse: clustered on COARSE_CELL_M (a fifth of
# the triangles, faceted up close but the same shapes); fast: the robot drawn with its collision shapes (about
# 3x less CPU per frame than full, and it looks like it). "auto" moves along this list both ways.
DETAILS = ("full", "reduced", "coarse", "fast")
REDUCED_CELL_M = settings().reduced_cell_m  # render.yaml says why
COARSE_CELL_M = settings().coarse_cell_m
CELLS = {"reduced": REDUCED_CELL_M, "coarse": COARSE_CELL_M}  # the details drawn from clustered meshes
AUTO_WINDOW = settings().auto_window  # frames a FrameStreamer with detail="auto" looks at before deciding


class Renderer:
    """Renders a world's state to RGB arrays. Make, use and close it in one thread.

    camera: a camera named in the scene ("main", "top", "side" where defined), a preset name (front/top/side/user;
    a scene camera of the same name wins), or an OrbitCamera.
    """

    def __init__(self, world: Any, width: int = 640, height: int = 480, *, shadows: bool = False,
                 reflections: bool = False, msaa: bool = False, detail: str = "full") -> None:
        import mujoco

        if detail not in DETAILS:
            raise ValueError(f"detail must be one of {', '.join(DETAILS)}, got {detail!r}")

        self._mj = mujoco
        self._world = world
        self._model = world.model
        # The GL context draws a copy of the same sizes (so it draws the world's MjData) with cheaper planes and,
        # at "reduced" and "coarse", lighter meshes; the world's own model is never changed.
        self._cell = CELLS.get(detail)
        self._draw_model = meshlod.draw_model(self._model, self._cell, world.lock)
        self._owner = threading.get_ident()
        self.width, self.height = int(width), int(height)
        self.backend = gl_backend()
        self._renderer = None
        self._renderer = self._make_renderer(msaa)  # uploads our copy's meshes: no world lock needed
        flags = self._renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = reflections
        self._option = mujoco.MjvOption()
        self._show_groups(detail)
        self.detail = detail
        self._camera_names = {mujoco.mj_id2name(self._model, mujoco.mjtObj.mjOBJ_CAMERA, i)
                              for i in range(self._model.ncam)} - {None}
        stat = self._model.stat
        self._preset_lookat: Vec3 = tuple(float(c) for c in stat.center)  # type: ignore[assignment]
        self._preset_scale = max(0.5, float(stat.extent) / 2.0)
        log.info("renderer %dx%d on %s (shadows=%s, msaa=%s, detail=%s)", self.width, self.height, self.backend,
                 shadows, msaa, detail)

    def _make_renderer(self, msaa: bool) -> Any:
        # The offscreen buffer size and MSAA sample count are read from the model when the GL context is made;
        # the draw model is our own copy, so they are set on it.
        vis = self._draw_model.vis
        vis.global_.offwidth = max(vis.global_.offwidth, self.width)
        vis.global_.offheight = max(vis.global_.offheight, self.height)
        if not msaa:
            vis.quality.offsamples = 0
        try:
            return self._mj.Renderer(self._draw_model, self.height, self.width)
        except Exception as e:  # GL errors come as ImportError, RuntimeError or ctypes errors depending on backend
            raise RenderError(f"cannot create a {self.backend} rendering context: {e}. "
                              "Try MUJOCO_GL=osmesa, or call select_gl_backend() before importing mujoco.") from e

    def _show_groups(self, detail: str) -> None:
        # Menagerie's convention: group 2 holds the detailed visual meshes (the Panda's are ~135k faces, most of
        # llvmpipe's per-frame work), group 3 the convex collision shapes (~3k faces), drawn at "fast".
        self._option.geomgroup[2] = int(detail != "fast")
        self._option.geomgroup[3] = int(detail == "fast")

    def set_detail(self, detail: str) -> None:
        """Draw at another detail from now on, in this GL context: the visual meshes are rewritten in the draw
        copy and uploaded again. A new context would cost far more (about 0.15 s to make and 0.3-0.4 s of CPU
        for llvmpipe to compile its shaders again on the first frame, no frames meanwhile)."""
        self._check_thread()
        if detail not in DETAILS:
            raise ValueError(f"detail must be one of {', '.join(DETAILS)}, got {detail!r}")
        cell = CELLS.get(detail)
        if cell != self._cell:  # at "fast" too: a mesh a visual geom uses may serve a shown geom as well
            ids = meshlod.set_cell(self._draw_model, self._model, cell)  # no lock: nothing writes a model's meshes
            self._renderer._gl_context.make_current()  # mujoco.Renderer keeps its context and MjrContext here
            for mid in ids:
                self._mj.mjr_uploadMesh(self._draw_model, self._renderer._mjr_context, mid)
            self._cell = cell
        self._show_groups(detail)
        self.detail = detail

    @property
    def world(self) -> Any:
        return self._world

    def is_current_for(self, world: Any) -> bool:
        """Whether this renderer can draw `world` as it is now (same world object, same model)."""
        return world is self._world and world.model is self._model

    @property
    def camera_names(self) -> list[str]:
        """Cameras the scene defines (presets are always available too)."""
        return sorted(self._camera_names)

    def default_view(self, name: str = "front") -> OrbitCamera:
        return preset(name, self._preset_lookat, self._preset_scale)

    def _check_thread(self) -> None:
        if self._renderer is None:
            raise RenderError("this renderer is closed")
        if threading.get_ident() != self._owner:
            raise RenderThreadError(
                f"this Renderer belongs to thread {self._owner} and was used from {threading.get_ident()}: a GL "
                "context is current in one thread only; render from other threads through FrameStreamer")

    def _mjv_camera(self, camera: Camera | None) -> Any:
        if camera is None:
            camera = "main" if "main" in self._camera_names else "front"
        if isinstance(camera, OrbitCamera):
            return camera.to_mjv()
        if isinstance(camera, str):
            if camera in self._camera_names:
                return camera
            if camera in PRESET_NAMES:
                return self.default_view(camera).to_mjv()
            known = ", ".join(self.camera_names + list(PRESET_NAMES))
            raise RenderError(f"unknown camera {camera!r}; this scene has: {known}")
        raise RenderError(f"camera must be a name or an OrbitCamera, got {type(camera).__name__}")

    def update_scene(self, camera: Camera | None = None) -> None:
        """Copy the world's current state into the render scene, under world.lock (reentrant)."""
        self._check_thread()
        cam = self._mjv_camera(camera)
        with self._world.lock:
            if self._world.model is not self._model:
                # A scene built for another model would read past the ends of this one's arrays.
                raise RenderError("the world's model was replaced; make a new Renderer for it")
            # The draw model is a copy: carry over what a program may change at run time for the picture.
            self._draw_model.geom_rgba[:] = self._model.geom_rgba
            self._draw_model.mat_rgba[:] = self._model.mat_rgba
            self._renderer.update_scene(self._world.data, cam, self._option)
        if isinstance(camera, OrbitCamera) and camera.fovy is not None:
            self._set_fovy(camera.fovy)

    def _set_fovy(self, fovy: float) -> None:
        # MuJoCo's free camera always uses the model's global fovy; widen or narrow the frustum it computed so an
        # orbit camera started from a scene camera keeps that camera's field of view.
        k = math.tan(math.radians(fovy) / 2) / math.tan(math.radians(float(self._model.vis.global_.fovy)) / 2)
        for eye in self._renderer.scene.camera:
            eye.frustum_top *= k
            eye.frustum_bottom *= k

    def draw(self, out: np.ndarray | None = None) -> np.ndarray:
        """Draw the last updated scene: (height, width, 3) uint8. No lock: the scene is our own copy.

        `out`, when given, receives the pixels (no new array per frame); it is what is returned.
        """
        self._check_thread()
        return self._renderer.render(out=out)

    def render(self, camera: Camera | None = None) -> np.ndarray:
        self.update_scene(camera)
        return self.draw()

    def close(self) -> None:
        if self._renderer is None:
            return
        self._check_thread()
        self._renderer.close()
        self._renderer = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

