"""Cameras for the renderer: an immutable `OrbitCamera`, the named preset views, and an orbit camera that starts
from one of the scene's own cameras. Pure apart from reading a model's camera (mujoco imported lazily, see
render_gl)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .render_gl import RenderError, Vec3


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


def as_orbit(camera: Camera | None, model: Any, data: Any, lock: Any) -> OrbitCamera:
    """The OrbitCamera showing what `camera` shows (None: the scene's "main" camera, else the front preset), so
    orbit and zoom can start from a named view. `lock` (the world's) is held while the scene camera is read."""
    if isinstance(camera, OrbitCamera):
        return camera
    import mujoco

    names = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) for i in range(model.ncam)}
    name = camera if camera is not None else ("main" if "main" in names else "front")
    if name in names:
        with lock:
            return orbit_from_model_camera(model, data, name)
    lookat = tuple(float(c) for c in model.stat.center)
    return preset(name, lookat, max(0.5, float(model.stat.extent) / 2.0))  # type: ignore[arg-type]
