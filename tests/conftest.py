"""Test-wide environment, set before any test module imports mujoco or gradio.

Without MUJOCO_GL, mujoco picks GLFW, which needs a display: on a headless machine the renderer then aborts the
whole pytest process instead of failing one test. `make test` exports the same values; this keeps a plain
`pytest` run safe too.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")
