"""A world's camera as a stream of JPEG frames: a `FrameStreamer` thread that owns its Renderer (a GL context is
current in one thread only, sim/render.py) and hands out the latest JPEG to any thread (the page's generator,
ui/stream.py). It draws only when the world or the camera changed, at most once per slot of a 1/fps grid
(`FrameGrid`), and with detail "auto" it steps the render detail down when frames do not fit the period and back
up when they would (sim/detail.py).
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from typing import Any, Self

import numpy as np

from ..sim.detail import DetailLadder, settings
from ..sim.render import AUTO_WINDOW, DETAILS, Camera, OrbitCamera, Renderer, RenderError, as_orbit
from .jpeg import encode_jpeg

log = logging.getLogger(__name__)

POLL_S = settings().poll_s  # how often the render thread looks for a change (render.yaml says why)


def _name_os_thread(name: bytes) -> None:
    """Give this thread its name in the OS too (Linux), so `top -H` and benchmarks/browser_stream.py can tell
    the render thread's CPU from the other Python threads'. Nothing happens where prctl is not there."""
    try:
        import ctypes

        ctypes.CDLL(None).prctl(15, name[:15], 0, 0, 0)  # 15: PR_SET_NAME
    except (OSError, AttributeError):
        pass


class FrameGrid:
    """Deadline-based pacing: frames at most `fps` a second, each on a grid of 1/fps that never drifts.

    `take(now)` says whether a frame may be drawn now (see there). A frame taken in its slot moves the next slot
    on by one period from the slot, not from `now`, so a frame drawn 3 ms late does not push every later frame
    3 ms back (a `sleep(1/fps)` after each frame would, and a 30 fps stream would show 28). A frame taken a
    whole period or more late, or after a pause, starts the grid again from `now`: no rushing to catch up.
    """

    def __init__(self, fps: float) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be positive, got {fps}")
        self.period = 1.0 / fps
        self._due: float | None = None  # when the next slot opens; None: at once

    def take(self, now: float, since: float | None = None) -> int | None:
        """None before the next slot opens; else the frame is taken, and the result is how many whole slots
        opened after `since` (when the change to draw may date from; default now) and before now unused."""
        due = self._due
        if due is not None and now < due:
            return None
        late = 0 if due is None else max(0, int((now - max(due, now if since is None else since)) / self.period))
        self._due = due + self.period if due is not None and now - due < self.period else now + self.period
        return late

    def wait(self, now: float) -> float:
        """Seconds until the next slot opens (0 if it is open)."""
        return 0.0 if self._due is None else max(0.0, self._due - now)


def _fingerprint(data: Any) -> bytes:
    """What a frame depends on that changes while a program runs; compared, not hashed, to be exact."""
    return b"".join(np.ascontiguousarray(a).tobytes() for a in (data.qpos, data.mocap_pos, data.mocap_quat))


class FrameStreamer:
    """Renders a world in its own thread at up to `fps`, only when the world or the camera changed.

    detail: "full", "reduced", "coarse", "fast" (see Renderer), or "auto": full until the median time of the last
    10 frames (update, draw, encode) exceeds the frame budget (1/fps), then the next level down, and back up when
    the level above is predicted to fit (sim/detail.py); `detail` says which is drawn now.

    Each JPEG carries "sc n=<frame> m=<missed> d=<detail>" in a comment segment: a page that counts the frames
    it draws can tell those it never drew (gaps in n) from grid slots the renderer could not serve while the
    world kept changing (m, also in stats()).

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
        self._missed = 0  # grid slots the world changed in but no frame was drawn (rendering fell behind)
        self._last_change: float | None = None  # when the previous frame of an unbroken run of changes began
        self._since: float | None = None  # since when the change now waiting for a frame may date
        self._last_print: bytes | None = None  # the world state and camera version the last frame drew
        self._last_camera = -1
        self._grid = FrameGrid(fps)
        self._renderer: Renderer | None = None  # made, used and closed by the render thread only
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
        with self._cond:
            world = self._world
        return as_orbit(self.camera, world.model, world.data, world.lock)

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
        _name_os_thread(b"FrameStreamer")
        try:
            self._renderer = self._make_renderer(self._world)
        except Exception as e:  # noqa: BLE001 - any failure is reported to the constructor's caller
            with self._cond:
                self._error = str(e)
            self._ready.set()
            return
        self._ready.set()
        try:
            while self._tick():
                pass
        except Exception as e:
            log.exception("render thread stopped")
            with self._cond:
                self._error = f"render thread stopped: {e}"
                self._stop = True
                self._cond.notify_all()
        finally:
            self._renderer.close()

    def _tick(self) -> bool:
        """One look at the world: draw it if it changed and its slot on the frame grid is open. False once stopped.

        A change is drawn at the first open slot of `FrameGrid` after it is seen. While the arm moves the world
        changes every 20 ms control chunk (a taped run's frames, sim/tape.py, or the live physics), faster than
        the grid, so every slot has a new state to draw and the frames come evenly at fps; the thread sleeps
        until the next slot after each frame rather than polling. A world that stops changing is looked at every
        POLL_S for two periods, then once a period (a camera control wakes the thread at once anyway).
        """
        started = time.monotonic()
        self._wake.clear()  # before reading the inputs, so a change made after this wakes the next wait
        with self._cond:
            if self._stop:
                return False
            world, camera, version, dirty = self._world, self._camera, self._camera_version, self._dirty
            self._dirty = False
        dirty = self._current_renderer(world) or dirty
        renderer = self._renderer
        with world.lock:
            if not renderer.is_current_for(world):  # the model was replaced meanwhile: next tick
                with self._cond:
                    self._dirty = True
                return True
            fp = _fingerprint(world.data)
            changed = dirty or fp != self._last_print or version != self._last_camera
            late = self._grid.take(started, self._since if self._since is not None else started) if changed \
                else None
            if late is not None:
                renderer.update_scene(camera)
        if late is not None:
            self._last_print, self._last_camera = fp, version
            self._publish(renderer, started, late)
            self._since = started  # blind while drawing: a change seen next may date from the frame's start
        elif changed:  # waiting for its slot
            if dirty:  # the forced redraw is still owed
                with self._cond:
                    self._dirty = True
            if self._since is None:
                self._since = started
        else:
            self._since = None
            if self._last_change is not None and started - self._last_change > 2 * self._period:
                self._last_change = None  # the world has been still: the next change starts a new run
        if changed:
            self._wake.wait(self._grid.wait(time.monotonic()))
        else:
            self._wake.wait(POLL_S if self._last_change is not None else self._period)
        return True

    def _current_renderer(self, world: Any) -> bool:
        """A new Renderer when the world changed, the same one at another detail when only that changed; True if
        either happened (a redraw is due then).

        Outside world.lock: building its model copy and uploading meshes takes a while, and physics must not
        wait for it."""
        current = self._renderer.is_current_for(world)
        if self._switch_to is None and current:
            return False
        if self._switch_to is not None:
            log.info("camera detail %s -> %s (frame budget %.0f ms)", self.detail, self._switch_to,
                     self._period * 1000)
            self.detail, self._switch_to = self._switch_to, None
            if current:  # the same world: the same GL context, its meshes swapped
                self._renderer.set_detail(self.detail)
                return True
        self._renderer.close()
        self._renderer = self._make_renderer(world)
        return True

    def _publish(self, renderer: Renderer, started: float, late: int) -> None:
        """Draw, encode and hand out a frame; `late`: grid slots that passed with a change waiting and no frame
        (counted as missed only within a run of changes: a world at rest asks for no frames)."""
        missed = late if self._last_change is not None else 0
        self._last_change = started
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
