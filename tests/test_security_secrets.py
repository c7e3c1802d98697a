"""An API key never leaves the process except in the Authorization header: not in stdout/stderr (human, --json,
debug tracebacks), traces, the skill library's SQLite files, exports, benchmark output, or the UI's settings
replies. Everything runs against a fake OpenAI-compatible server on 127.0.0.1 with a sentinel key."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from fault_server import FaultServer
from http_fakes import completion

SENTINEL = "sk-test-SENTINEL123"


def answer(body):
    """Coder: a pick-and-place of two different objects per call; evaluator ok; short summary/docs."""
    props = body.get("response_format", {}).get("json_schema", {}).get("schema", {}).get("properties", {})
    if "program" in props:
        answer.n += 1
        a, b = [("Cube3", "Cube1"), ("Apple", "Cube2"), ("Orange", "Cube1")][answer.n % 3]
        return completion(json.dumps({"program": [
            {"function": "grasp_object", "args": {"name": a}},
            {"function": "move_to_object", "args": {"name": b, "offset_z": 0.1}},
            {"function": "release_object", "args": {}}]}))
    if "ok" in props:
        return completion('{"ok": true, "feedback": ""}')
    if "summary" in props:
        return completion('{"summary": "Done."}')
    return completion('{"name": "stack_object", "description": "Put one object on another.", "params": {}}')


answer.n = -1


def sc(args, tmp_path, **extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SKILLCOMPOSER_", "OPENAI_"))}
    env.update(HOME=str(tmp_path), MUJOCO_GL=env.get("MUJOCO_GL", "egl"), SKILLCOMPOSER_API_KEY=SENTINEL, **extra)
    return subprocess.run([sys.executable, "-m", "skillcomposer.cli", *args], capture_output=True, text=True,
                          env=env, timeout=900, check=False, cwd=tmp_path)


def leaks(tmp_path: Path, outputs: list[str]) -> list[str]:
    found = [f"output {i}" for i, text in enumerate(outputs) if SENTINEL in text]
    for f in tmp_path.rglob("*"):
        if f.is_file() and SENTINEL.encode() in f.read_bytes():
            found.append(str(f.relative_to(tmp_path)))
    return found


@pytest.mark.slow
def test_key_reaches_only_the_authorization_header(tmp_path):
    db, trace, export = tmp_path / "lib.db", tmp_path / "trace.jsonl", tmp_path / "skills.json"
    outputs = []
    with FaultServer("ok", answer=answer) as srv:
        common = ["--llm", "openai", "--base-url", srv.url, "--model", "m"]
        p = sc(["run", *common, "--json", "--db", str(db), "--trace", str(trace), "--variant", "full",
                "put the green cube on the red cube", "put the apple on the blue cube"], tmp_path)
        outputs += [p.stdout, p.stderr]
        assert p.returncode == 0, p.stderr
        lines = [json.loads(x) for x in p.stdout.splitlines() if x.strip()]
        assert lines[1]["learned"], "the second run learned a macro (the db and export hold something)"
        p = sc(["run", *common, "--db", str(db), "put the orange on the red cube"], tmp_path)  # human output
        outputs += [p.stdout, p.stderr]
        bench = sc(["bench", *common, "--variants", "full", "--scenes", "objects", "--runs", "1", "--prompts", "1",
                    "--jobs", "1", "--out", str(tmp_path / "bench"), "--no-progress"], tmp_path)
        outputs += [bench.stdout, bench.stderr]
        assert bench.returncode == 0, bench.stderr
        srv.mode = "500"  # a failure with tracebacks on
        p = sc(["run", *common, "--json", "--timeout", "1", "x"], tmp_path, SKILLCOMPOSER_DEBUG="1")
        outputs += [p.stdout, p.stderr]
        assert p.returncode == 1
    for args in (["skills", "--db", str(db), "export", str(export)], ["skills", "--db", str(db), "list"]):
        p = sc(args, tmp_path)
        outputs += [p.stdout, p.stderr]
        assert p.returncode == 0, p.stderr
    assert export.exists() and trace.exists() and (tmp_path / "bench" / "episodes.jsonl").exists()
    sent = [{k.lower(): v for k, v in h["headers"].items()}.get("authorization") for h in srv.posts]
    assert set(sent) == {f"Bearer {SENTINEL}"}  # every request carried it
    assert leaks(tmp_path, outputs) == []
    print(f"\nAPI key: {len(srv.posts)} requests carried it; {sum(1 for _ in tmp_path.rglob('*'))} files and "
          f"{len(outputs)} outputs checked, no copy found")


def test_ui_settings_never_echo_the_key():
    pytest.importorskip("gradio")
    from skillcomposer.config import Config
    from skillcomposer.skills.library import SkillLibrary
    from skillcomposer.ui.app import App, backend_banner

    with SkillLibrary() as lib:
        app = App(Config(), lib)
        status, banner = app.apply_settings("tab1", "openai", "m", "http://127.0.0.1:9/v1", SENTINEL, "full", True)
        session = app.user("tab1").session
        assert session.config.llm.api_key == SENTINEL  # taken
        shown = [status, banner or "", backend_banner(session.config), repr(session.config), session.label,
                 json.dumps(app.chat_of("tab1"))]
        assert "API key set (hidden)" in banner
        assert not [s for s in shown if SENTINEL in s]
        app.close("tab1")
