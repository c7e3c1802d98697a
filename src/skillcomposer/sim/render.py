"""Headless rendering of a World: a per-thread `Renderer`, an `OrbitCamera`, and a `FrameStreamer` thread.

Facts this design rests on (measured on the 2-core llvmpipe machines, see benchmarks/render_fps.py):
- An EGL/OSMesa context is current in one thread only, so a Renderer is made, used and closed in one thread.
  Other threads (a UI, an HTTP handler) get frames from a `FrameStreamer`, which owns its Renderer in its own
  thread and hands out JPEG bytes.
- Shadows, reflections and MSAA cost a factor of 5-10 on llvmpipe; they are off unless asked for.
- mujoco binds its GL backend from MUJOCO_GL when it is first imported, which is why this module imports
  mujoco lazily: `select_gl_backend()` must be able to run before anything imports mujoco.

The world is anything with `.model` (MjModel), `.data` (MjData) and `.lock` (an RLock held while stepping).
The lock is held only while the scene is copied out of `world.data`, never during drawing or readback.
"""

from __future__ import annotations

import io
import logging
import math
import os
import subprocess
import sys
import threading
import time
from collections import deque
from dataclasses import dataclass, replace
from typing import Any, Self

import numpy as np

from ..core.errors import SkillComposerError
from .detail import DetailLadder, settings

log = logging.getLogger(__name__)

Vec3 = tuple[float, float, float]


class RenderError(SkillComposerError, RuntimeError):
    """Rendering cannot start or continue (no GL backend, unknown camera, closed renderer)."""


class RenderThreadError(RenderError):
    """A Renderer was used from a thread other than the one that made it."""


# ---------------------------------------------------------------- GL backend


def gl_backend() -> str:
    """The backend mujoco bound at import: "egl", "osmesa", "glfw", ... (imports mujoco)."""
    from mujoco.rendering.classic import gl_context

    cls = getattr(gl_context, "GLContext", None)
    module = getattr(cls, "__module__", "") or ""
    return module.rsplit(".", 1)[-1] if module.startswith("mujoco.") else "unavailable"


_PROBE = (
    "import mujoco\n"
    "m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom size=\".1\"/></worldbody></mujoco>')\n"
    "r = mujoco.Renderer(m, 16, 16); r.update_scene(mujoco.MjData(m)); r.render(); r.close()\n"
)


def probe_gl_backend(name: str, timeout: float = 60.0) -> str | None:
    """Try to render one tiny frame with MUJOCO_GL=name in a child process; None if it worked, else why not.

    A child process, because a failed EGL attempt leaves PyOpenGL bound to EGL in this one.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"}
    env["MUJOCO_GL"] = name
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True,
                              timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        return f"{name}: probe timed out after {timeout:.0f} s"
    if done.returncode == 0:
        return None
    lines = [ln for ln in done.stderr.strip().splitlines() if ln.strip()]
    return f"{name}: {lines[-1] if lines else f'exit code {done.returncode}'}"


def select_gl_backend(environ: dict[str, str] | None = None) -> tuple[str, str]:
    """Choose MUJOCO_GL before mujoco is imported: EGL if it works here, else OSMesa. Returns (backend, why).

    Call it first thing in an entry point. An explicit MUJOCO_GL other than egl is honoured untested. Once mujoco
    is imported the choice is fixed; this then only reports it.
    """
    env = os.environ if environ is None else environ
    if "mujoco" in sys.modules:
        return gl_backend(), "mujoco was already imported, so its backend is fixed"
    wanted = env.get("MUJOCO_GL", "").strip().lower() or "egl"
    if wanted != "egl":
        env["MUJOCO_GL"] = wanted
        return wanted, f"MUJOCO_GL={wanted} was set"
    egl_error = probe_gl_backend("egl")
    if egl_error is None:
        env["MUJOCO_GL"] = "egl"
        return "egl", "EGL works"
    osmesa_error = probe_gl_backend("osmesa")
    if osmesa_error is None:
        env["MUJOCO_GL"] = "osmesa"
        log.warning("EGL rendering failed (%s); using OSMesa", egl_error)
        return "osmesa", f"EGL failed ({egl_error}); OSMesa works"
    raise RenderError(f"no headless GL backend works: {egl_error}; {osmesa_error} "
                      "(install libegl1 libegl-mesa0 or libosmesa6)")


# ---------------------------------------------------------------- cameras


@dataclass(frozen=True)
class OrbitCamera:
    """A camera circling `lookat`. Degrees; azimuth 90 looks along +y (the user's view), elevation < 0 looks down.

    Immutable: orbit/zoom return a new camera, so a camera can be handed to another thread safely.
    """

    azimuth: float = 90.0
    elevation: float = -30.0
    distance: float = 1.8
    lookat: Vec3 = (0.0, 0.0, 0.75)
    fovy: float | None = None  # vertical field of view, degrees; None: the model's free-camera fovy

    MIN_DISTANCE = 0.1
    MAX_DISTANCE = 20.0

    def orbit(self, d_az: float, d_el: float) -> OrbitCamera:
        # Elevation stops short of +-90 degrees, where the view direction and "up" coincide.
        return replace(self, azimuth=(self.azimuth + d_az) % 360.0,
                       elevation=min(89.0, max(-89.9, self.elevation + d_el)))

    def zoom(self, factor: float) -> OrbitCamera:
        """factor > 1 moves closer (the distance is divided by it)."""
        if not factor > 0:
            raise ValueError(f"zoom factor must be positive, got {factor}")
        return replace(self, distance=min(self.MAX_DISTANCE, max(self.MIN_DISTANCE, self.distance / factor)))

    def position(self) -> Vec3:
        az, el = math.radians(self.azimuth), math.radians(self.elevation)
        f = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))
        return tuple(self.lookat[i] - self.distance * f[i] for i in range(3))  # type: ignore[return-value]

    def to_mjv(self) -> Any:
        import mujoco

        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.azimuth, cam.elevation, cam.distance = self.azimuth, self.elevation, self.distance
        cam.lookat[:] = self.lookat
        return cam


PRESET_NAMES = ("front", "top", "side", "user")


def preset(name: str, lookat: Vec3 = (0.0, 0.0, 0.75), scale: float = 1.0) -> OrbitCamera:
    """Named views in our frame (x = user's right, y = away from the user), around `lookat`.

    front: from the user's side, high enough to see the whole table and the robot behind it.
    user:  the operator's eye view, lower and closer (what "left/right/in front" refer to).
    top:   straight down, the user's right at the image's right and the robot at the top.
    side:  from the user's right, looking left.
    `scale` multiplies the distances (a scene's size, e.g. model.stat.extent / 2).
    """
    views = {
        "front": OrbitCamera(90.0, -40.0, 1.9 * scale, lookat),
        "user": OrbitCamera(90.0, -25.0, 1.3 * scale, lookat),
        "top": OrbitCamera(90.0, -89.9, 2.3 * scale, lookat),
        "side": OrbitCamera(180.0, -25.0, 1.7 * scale, lookat),
    }
    if name not in views:
        raise ValueError(f"unknown camera preset {name!r}; presets are {', '.join(PRESET_NAMES)}")
    return views[name]


def orbit_from_model_camera(model: Any, data: Any, name: str, distance: float | None = None) -> OrbitCamera:
    """An OrbitCamera that sees what the named model camera sees, so orbiting can start from it.

    The look-at point is where the camera's axis meets the plane z = model.stat.center's height (or `distance`
    along the axis when given, or when the axis does not look down).
    """
    import mujoco

    cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, name)
    if cid < 0:
        raise RenderError(f"the scene has no camera named {name!r}")
    pos = np.array(data.cam_xpos[cid], dtype=float)
    forward = -np.array(data.cam_xmat[cid], dtype=float).reshape(3, 3)[:, 2]  # cameras look along their -z
    if distance is None:
        dz = float(model.stat.center[2]) - pos[2]
        distance = dz / forward[2] if forward[2] < -1e-3 and dz < 0 else float(model.stat.extent)
    lookat = pos + distance * forward
    elevation = math.degrees(math.asin(max(-1.0, min(1.0, forward[2]))))
    azimuth = math.degrees(math.atan2(forward[1], forward[0])) % 360.0
    return OrbitCamera(azimuth, elevation, float(distance), (float(lookat[0]), float(lookat[1]), float(lookat[2])),
                       fovy=float(model.cam_fovy[cid]))


Camera = str | OrbitCamera
# full: menagerie's visual meshes as shipped; reduced: the same meshes clustered on a REDUCED_CELL_M grid (about
# half the triangles, the same picture to within a few pixels); fast: the robot drawn with its collision shapes
# (about 3x less CPU per frame than full, and it looks like it). "auto" moves along this list both ways.
DETAILS = ("full", "reduced", "fast")
REDUCED_CELL_M = settings().reduced_cell_m  # render.yaml says why
AUTO_WINDOW = settings().auto_window  # frames a FrameStreamer with detail="auto" looks at before deciding


# ---------------------------------------------------------------- renderer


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
        # at "reduced", lighter meshes; the world's own model is never changed.
        from .meshlod import draw_model

        self._draw_model = draw_model(self._model, REDUCED_CELL_M if detail == "reduced" else None, world.lock)
        self._owner = threading.get_ident()
        self.width, self.height = int(width), int(height)
        self.backend = gl_backend()
        self._renderer = None
        self._renderer = self._make_renderer(msaa)  # uploads our copy's meshes: no world lock needed
        flags = self._renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = reflections
        self._option = mujoco.MjvOption()
        if detail == "fast":
            # Menagerie's convention: group 2 holds the detailed visual meshes (the Panda's are ~135k faces, most
            # of llvmpipe's per-frame work), group 3 the convex collision shapes (~3k faces).
            self._option.geomgroup[2] = 0
            self._option.geomgroup[3] = 1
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


# ---------------------------------------------------------------- streamer


def _fingerprint(data: Any) -> bytes:
    """What a frame depends on that changes while a program runs; compared, not hashed, to be exact."""
    return b"".join(np.ascontiguousarray(a).tobytes() for a in (data.qpos, data.mocap_pos, data.mocap_quat))


class FrameStreamer:
    """Renders a world in its own thread at up to `fps`, only when the world or the camera changed.

    detail: "full", "reduced", "fast" (see Renderer), or "auto": full until the median time of the last 10 frames
    (update, draw, encode) exceeds the frame budget (1/fps), then the next level down, and back up when the
    level above is predicted to fit (sim/detail.py); `detail` says which is drawn now.

    Each JPEG carries "sc n=<frame> m=<missed> d=<detail>" in a comment segment: a page that counts the frames
    it draws can tell those it never drew (gaps in n) from ticks the renderer could not serve while the world
    kept changing (m, also in stats()).

    Other threads read `latest_jpeg()`, `frame_count`, `fps`, or block in `wait_for_frame(after)`. Camera
    controls (set_camera, orbit, zoom, reset_camera) may be called from any thread. The constructor returns once
    the render thread has its Renderer, and raises RenderError if it could not make one.
    """

    def __init__(self, world: Any, camera: Camera | None = None, *, fps: float = 20.0, width: int = 640,
                 height: int = 480, quality: int = 80, detail: str = "auto", **renderer_options: Any) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be positive, got {fps}")
        if detail not in (*DETAILS, "auto"):
            raise ValueError(f"detail must be one of {', '.join(DETAILS)}, auto; got {detail!r}")
        # auto: start with full detail, step down when frames do not fit the period, back up when they would.
        self._ladder = DetailLadder(DETAILS, 1.0 / fps, AUTO_WINDOW) if detail == "auto" else None
        self.detail = "full" if self._ladder else detail
        self._switch_to: str | None = None
        self._world = world
        self._period = 1.0 / fps
        self._size = (width, height)
        self._quality = quality
        self._renderer_options = renderer_options
        self._home: Camera | None = camera
        self._camera: Camera | None = camera
        self._camera_version = 0
        self._cond = threading.Condition()
        self._wake = threading.Event()
        self._stop = False
        self._dirty = True
        self._jpeg: bytes | None = None
        self._frames = 0
        self._missed = 0  # frame ticks the world changed in but no frame was drawn (rendering fell behind)
        self._last_change: float | None = None  # when the previous frame of an unbroken run of changes began
        self._pixels: np.ndarray | None = None  # the readback buffer, reused frame after frame
        self._stamps: deque[float] = deque(maxlen=30)
        self._timings: dict[str, float] = {}
        self._error: str | None = None
        self._ready = threading.Event()
        self.backend = ""
        self._thread = threading.Thread(target=self._run, name="FrameStreamer", daemon=True)
        self._thread.start()
        self._ready.wait()
        if self._error is not None:
            self._thread.join()
            raise RenderError(self._error)

    # --- reading frames

    def latest_jpeg(self) -> bytes | None:
        with self._cond:
            return self._jpeg

    @property
    def frame_count(self) -> int:
        with self._cond:
            return self._frames

    def wait_for_frame(self, after: int = 0, timeout: float | None = None) -> tuple[int, bytes | None]:
        """Block until a frame newer than `after` exists (or timeout / close); returns (frame_count, jpeg)."""
        with self._cond:
            self._cond.wait_for(lambda: self._frames > after or self._stop, timeout)
            return self._frames, self._jpeg

    @property
    def fps(self) -> float:
        """Frames per second over the last (up to) 30 rendered frames; 0 before there are two."""
        with self._cond:
            s = list(self._stamps)
        return (len(s) - 1) / (s[-1] - s[0]) if len(s) > 1 and s[-1] > s[0] else 0.0

    def stats(self) -> dict[str, Any]:
        with self._cond:
            timings = dict(self._timings)
            frames, error = self._frames, self._error
            missed = self._missed
        return {"frames": frames, "missed": missed, "fps": round(self.fps, 1), "backend": self.backend,
                "detail": self.detail, "error": error,
                **{k: round(v * 1000, 1) for k, v in timings.items()}}

    @property
    def error(self) -> str | None:
        """Why the render thread stopped, if it stopped on an error."""
        with self._cond:
            return self._error

    # --- camera and world

    @property
    def camera(self) -> Camera | None:
        with self._cond:
            return self._camera

    def set_camera(self, camera: Camera | None, home: bool = False) -> None:
        with self._cond:
            self._camera = camera
            if home:
                self._home = camera
            self._camera_version += 1
        self._wake.set()

    def orbit(self, d_az: float, d_el: float) -> None:
        self.set_camera(self._as_orbit().orbit(d_az, d_el))

    def zoom(self, factor: float) -> None:
        self.set_camera(self._as_orbit().zoom(factor))

    def reset_camera(self) -> None:
        with self._cond:
            home = self._home
        self.set_camera(home)

    def _as_orbit(self) -> OrbitCamera:
        cam = self.camera
        if isinstance(cam, OrbitCamera):
            return cam
        model, data = self._world.model, self._world.data
        import mujoco

        names = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) for i in range(model.ncam)}
        name = cam if cam is not None else ("main" if "main" in names else "front")
        if name in names:
            with self._world.lock:
                return orbit_from_model_camera(model, data, name)
        lookat = tuple(float(c) for c in model.stat.center)
        return preset(name, lookat, max(0.5, float(model.stat.extent) / 2.0))  # type: ignore[arg-type]

    def set_world(self, world: Any) -> None:
        """Stream another world from now on (e.g. after a scene change); the render thread makes a new Renderer."""
        with self._cond:
            self._world = world
            self._dirty = True
        self._wake.set()

    def notify(self) -> None:
        """Ask for a new frame even if the state looks unchanged (e.g. colours changed)."""
        with self._cond:
            self._dirty = True
        self._wake.set()

    # --- the render thread

    def _make_renderer(self, world: Any) -> Renderer:
        renderer = Renderer(world, *self._size, detail=self.detail, **self._renderer_options)
        self.backend = renderer.backend
        return renderer

    def _run(self) -> None:
        renderer = None
        try:
            renderer = self._make_renderer(self._world)
        except Exception as e:  # noqa: BLE001 - any failure is reported to the constructor's caller
            with self._cond:
                self._error = str(e)
            self._ready.set()
            return
        self._ready.set()
        last_print: bytes | None = None
        last_camera = -1
        try:
            while True:
                started = time.monotonic()
                self._wake.clear()  # before reading the inputs, so a change made after this wakes the next wait
                with self._cond:
                    if self._stop:
                        break
                    world, camera, version, dirty = self._world, self._camera, self._camera_version, self._dirty
                    self._dirty = False
                # A new renderer (another detail, another world) is made outside world.lock: building its
                # model copy and uploading meshes takes a while, and physics must not wait for it.
                if self._switch_to is not None:
                    log.info("camera detail %s -> %s (frame budget %.0f ms)", self.detail, self._switch_to,
                             self._period * 1000)
                    self.detail, self._switch_to = self._switch_to, None
                    renderer.close()
                    renderer = self._make_renderer(world)
                    dirty = True
                if not renderer.is_current_for(world):
                    renderer.close()
                    renderer = self._make_renderer(world)
                    dirty = True
                with world.lock:
                    if not renderer.is_current_for(world):  # the model was replaced meanwhile: next tick
                        with self._cond:
                            self._dirty = True
                        continue
                    fp = _fingerprint(world.data)
                    changed = dirty or fp != last_print or version != last_camera
                    if changed:
                        renderer.update_scene(camera)
                if changed:
                    last_print, last_camera = fp, version
                    self._publish(renderer, started)
                else:
                    self._last_change = None
                self._wake.wait(max(0.0, self._period - (time.monotonic() - started)))
        except Exception as e:
            log.exception("render thread stopped")
            with self._cond:
                self._error = f"render thread stopped: {e}"
                self._stop = True
                self._cond.notify_all()
        finally:
            if renderer is not None:
                renderer.close()

    def _count_missed(self, started: float) -> int:
        """Whole frame periods since the last frame of this run of changes that got no frame of their own."""
        last, self._last_change = self._last_change, started
        if last is None:
            return 0
        return max(0, int((started - last) / self._period + 0.5) - 1)

    def _publish(self, renderer: Renderer, started: float) -> None:
        missed = self._count_missed(started)
        t0 = time.monotonic()
        shape = (renderer.height, renderer.width, 3)
        if self._pixels is None or self._pixels.shape != shape:
            self._pixels = np.empty(shape, dtype=np.uint8)
        image = renderer.draw(out=self._pixels)
        t1 = time.monotonic()
        with self._cond:
            n, missed = self._frames + 1, self._missed + missed
        jpeg = encode_jpeg(image, self._quality, comment=f"sc n={n} m={missed} d={self.detail}")
        t2 = time.monotonic()
        with self._cond:
            self._jpeg = jpeg
            self._frames, self._missed = n, missed
            self._stamps.append(t2)
            self._timings = {"update_ms": t0 - started, "draw_ms": t1 - t0, "encode_ms": t2 - t1}
            self._cond.notify_all()
        if self._ladder is not None:  # the whole frame's work counts: keeping up means all of it fits
            self._switch_to = self._ladder.record(t2 - started)

    def close(self, timeout: float = 10.0) -> None:
        """Stop the thread, which frees its GL context, and wait for it."""
        with self._cond:
            self._stop = True
            self._cond.notify_all()
        self._wake.set()
        self._thread.join(timeout)
        if self._thread.is_alive():
            raise RenderError(f"render thread did not stop within {timeout} s")

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
