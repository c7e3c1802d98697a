"""`skillcomposer.program` is pure: importing it loads no simulator, LLM client, UI, Stitch or other room."""

import json
import subprocess
import sys

HEAVY = ("mujoco", "gradio", "openai", "stitch_core", "numpy", "llama_cpp")
OTHER_ROOMS = ("sim", "llm", "agent", "ui", "skills", "planner", "bench", "session", "cli", "config")


def test_import_is_pure():
    code = ("import json, sys; import skillcomposer.program; import skillcomposer.program.sexpr; "
            "print(json.dumps(sorted(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    modules = json.loads(out)
    heavy = [m for m in modules if m.split(".")[0] in HEAVY]
    rooms = [m for m in modules if m.startswith("skillcomposer.") and m.split(".")[1] in OTHER_ROOMS]
    assert not heavy and not rooms, (heavy, rooms)
    assert "skillcomposer.program.validate" in modules
