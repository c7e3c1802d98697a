"""Choosing the headless GL backend (EGL, else OSMesa) before mujoco is imported, and probing one in a child."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported; CI sets it too

import mujoco  # noqa: F401 - imported on purpose: the backend must then be reported as fixed

from skillcomposer.sim import render_gl as G


def test_backend_is_reported_and_fixed_once_mujoco_is_imported():
    env: dict[str, str] = {}
    backend, why = G.select_gl_backend(env)
    assert backend == G.gl_backend() and "already imported" in why
    assert env == {}


def test_probe_reports_a_backend_that_cannot_work():
    why = G.probe_gl_backend("nonsense")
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
