"""Headless GL set-up for rendering: which backend mujoco binds (EGL, else OSMesa), and the render errors.

mujoco binds its GL backend from MUJOCO_GL when it is first imported, which is why nothing here imports mujoco
at module level: `select_gl_backend()` must be able to run before anything imports mujoco. The small types the
camera and renderer modules share live here too, so those two import this one and not each other.
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys

from ..core.errors import SkillComposerError

log = logging.getLogger(__name__)

Vec3 = tuple[float, float, float]


class RenderError(SkillComposerError, RuntimeError):
    """Rendering cannot start or continue (no GL backend, unknown camera, closed renderer)."""


class RenderThreadError(RenderError):
    """A Renderer was used from a thread other than the one that made it."""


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

