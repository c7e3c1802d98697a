"""The `skillcomposer` command as users and scripts run it: a subprocess, exit codes, JSON lines, no tracebacks."""

import functools
import json
import os
import subprocess
import sys

import pytest
from http_fakes import FakeOpenAIServer, completion, free_port


def sc(*args, env_extra=None, home=None):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SKILLCOMPOSER_", "OPENAI_"))}
    env["HOME"] = str(home) if home else env.get("HOME", "/tmp")
    env.setdefault("MUJOCO_GL", "egl")
    env.update(env_extra or {})
    p = subprocess.run([sys.executable, "-m", "skillcomposer.cli", *args], capture_output=True, text=True,
                       env=env, timeout=600, check=False)
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout, p.stderr
    return p


def json_lines(p):
    return [json.loads(line) for line in p.stdout.splitlines() if line.strip()]


def needs_world():
    pass  # a broken import fails the test, never skips it


# ---- usage and configuration: exit 2 with a message naming the fix --------------------------------------------

def test_no_command_prints_help_and_exits_2():
    p = sc()
    assert p.returncode == 2 and "run" in p.stderr


def test_bad_scene_is_usage_error():
    p = sc("run", "--scene", "kitchen", "x")
    assert p.returncode == 2 and "invalid choice: 'kitchen'" in p.stderr


def test_openai_without_endpoint_names_the_fix(tmp_path):
    p = sc("run", "--llm", "openai", "--json", "Grab the green cube", home=tmp_path)
    assert p.returncode == 2 and p.stdout == ""
    assert "no LLM configured: set SKILLCOMPOSER_BASE_URL" in p.stderr and "--llm offline" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_bad_config_file(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("llm: {backend: openai, base_url: 'ftp://x'}\n")
    p = sc("run", "--config", str(cfg), "x", home=tmp_path)
    assert p.returncode == 2 and "must start with http" in p.stderr


def test_help_lists_room_commands_even_when_missing():
    p = sc("--help")
    assert p.returncode == 0
    for room in ("run", "skills", "ui", "bench"):
        assert room in p.stdout


# ---- against a real HTTP endpoint on 127.0.0.1 ------------------------------------------------------------------

def scripted(body):
    """Coder: grasp the first object the schema allows; evaluator: ok; summarizer/documenter: short answers."""
    props = body.get("response_format", {}).get("json_schema", {}).get("schema", {}).get("properties", {})
    if "program" in props:
        for variant in props["program"]["items"]["anyOf"]:
            if variant["properties"]["function"]["const"] == "grasp_object":
                name = variant["properties"]["args"]["properties"]["name"]["enum"][0]
                return 200, completion(json.dumps({"program": [
                    {"function": "grasp_object", "args": {"name": name}}]}))
    if "ok" in props:
        return 200, completion('{"ok": true, "feedback": ""}')
    if "summary" in props:
        return 200, completion('{"summary": "Picked it up."}')
    return 200, completion('{"name": "pick_up", "description": "Pick something up.", "params": {}}')


def test_scripted_endpoint_end_to_end_json_contract(tmp_path):
    needs_world()
    with FakeOpenAIServer(scripted) as srv:
        p = sc("run", "--llm", "openai", "--base-url", srv.url, "--json", "--scene", "objects",
               "--variant", "coder+eval", "Grab the first object", home=tmp_path)
    assert p.returncode == 0, p.stderr
    (line,) = json_lines(p)
    assert set(line) >= {"prompt", "accepted", "attempts", "program", "expanded", "skills_used", "summary",
                         "error", "timings", "world"}
    assert line["accepted"] is True and line["attempts"] == 1 and line["error"] is None
    assert line["program"][0]["function"] == "grasp_object" and line["summary"] == "Picked it up."
    held = line["program"][0]["args"]["name"]
    assert line["world"]["objects"][held]["held"] is True
    assert "person" not in line["world"]
    assert line["tokens"]["prompt"] > 0
    assert any("response_format" in r for r in srv.requests)


@functools.cache
def _world_initial_text(scene):
    from skillcomposer.sim.world import World

    return json.dumps(World(scene).state())


def _world_initial(scene="objects"):
    return json.loads(_world_initial_text(scene))


@pytest.mark.parametrize("case", ["down", "500", "slow"])
def test_endpoint_failures_one_line_exit_1_world_unchanged(tmp_path, case):
    needs_world()
    extra = ["--timeout", "0.5", "--variant", "coder+eval"]
    if case == "down":
        url = f"http://127.0.0.1:{free_port()}/v1"
        p = sc("run", "--llm", "openai", "--base-url", url, "--model", "m", "--json", *extra,
               "Grab the green cube", "Stack all the cubes", home=tmp_path)
    else:
        handler = (lambda b: (500, {"error": {"message": "boom"}})) if case == "500" else None
        with FakeOpenAIServer(handler, delay=2.0 if case == "slow" else 0.0) as srv:
            url = srv.url
            p = sc("run", "--llm", "openai", "--base-url", url, "--model", "m", "--json", *extra,
                   "Grab the green cube", "Stack all the cubes", home=tmp_path,
                   env_extra={})
    assert p.returncode == 1, p.stderr
    first, second = json_lines(p)
    assert first["accepted"] is False and first["program"] is None
    msg = first["error"]
    assert "\n" not in msg and url.rstrip("/") in msg and "--llm offline" in msg
    expected = {"down": "cannot reach LLM endpoint", "500": "HTTP 500", "slow": "did not answer within 0.5 s"}
    assert expected[case] in msg
    assert second["error"].startswith("skipped: the LLM endpoint failed")  # no second wait on a dead endpoint
    assert first["world"] == _world_initial()


def test_human_output_and_offline_default(tmp_path):
    needs_world()
    p = sc("run", "--scene", "objects", "Grab the apple", "Grab the torch", home=tmp_path)
    assert "using the offline planner" in p.stderr
    assert p.returncode == 1  # the second prompt is refused
    out = p.stdout.splitlines()
    assert out[0].startswith("✓ Grab the apple") and any("grasp_object" in x for x in out)
    refused = next(x for x in out if x.startswith("✗ Grab the torch"))
    assert refused and any("torch" in x and "Nothing was run" in x for x in out)


def test_db_persists_the_library_between_runs(tmp_path):
    needs_world()
    pairs = iter([("Cube3", "Cube1"), ("Apple", "Cube2")])

    def handler(body):
        props = body.get("response_format", {}).get("json_schema", {}).get("schema", {}).get("properties", {})
        if "program" in props:
            a, b = next(pairs)
            return 200, completion(json.dumps({"program": [
                {"function": "grasp_object", "args": {"name": a}},
                {"function": "move_to_object", "args": {"name": b}},
                {"function": "release_object", "args": {}}]}))
        return scripted(body)

    db = tmp_path / "lib.db"
    with FakeOpenAIServer(handler) as srv:
        runs = [sc("run", "--llm", "openai", "--base-url", srv.url, "--json", "--db", str(db), prompt,
                   home=tmp_path) for prompt in ("put the green cube on the red cube", "put the apple on the blue cube")]
    first, second = (json_lines(p)[0] for p in runs)
    assert runs[0].returncode == 0 and runs[1].returncode == 0, runs[1].stderr
    assert first["learned"] == []
    assert second["learned"], "the second run saw the first run's program in the library"


# ---- room commands ------------------------------------------------------------------------------------------

def test_every_room_command_is_registered():
    from skillcomposer import cli

    sub = cli.build_parser()._subparsers._group_actions[0]
    assert {"run", "skills", "ui", "bench", "study"} <= set(sub.choices)


def test_a_broken_room_fails_loudly_at_import(monkeypatch):
    """No placeholder command for a missing room: a broken install is an ImportError, not a half-working CLI."""
    import importlib

    import skillcomposer.bench
    import skillcomposer.cli

    monkeypatch.delitem(sys.modules, "skillcomposer.cli")
    monkeypatch.setitem(sys.modules, "skillcomposer.bench.cli", None)  # as if the room were not installed
    monkeypatch.delattr(skillcomposer.bench, "cli")
    with pytest.raises(ImportError, match="skillcomposer.bench.cli"):
        importlib.import_module("skillcomposer.cli")


def test_local_backend_with_a_missing_gguf_is_a_config_error(tmp_path):
    p = sc("run", "--llm", "local", "--gguf", str(tmp_path / "none.gguf"), "--json", "x", home=tmp_path)
    assert p.returncode == 2 and p.stdout == ""
    assert "GGUF file" in p.stderr and "not found" in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_api_key_is_never_printed(tmp_path):
    p = sc("run", "--llm", "openai", "--base-url", "not-a-url", "x", home=tmp_path,
           env_extra={"SKILLCOMPOSER_API_KEY": "sk-super-secret-999"})
    assert p.returncode == 2 and "sk-super-secret" not in p.stderr + p.stdout


def test_skills_take_db_after_the_action_as_the_readme_writes_it(tmp_path):
    """README: `skillcomposer skills list|show NAME|export FILE|... --db skills.db`; argparse used to stop at
    "unrecognized arguments: --db" unless --db came before the action."""
    corpus = tmp_path / "c.jsonl"
    calls = [{"function": "grasp_object", "args": {"name": "Cube3"}},
             {"function": "move_to_object", "args": {"name": "Cube1"}}, {"function": "release_object", "args": {}}]
    corpus.write_text("".join(json.dumps({"prompt": f"p{i}", "program": calls}) + "\n" for i in range(3)))
    db = str(tmp_path / "skills.db")
    p = sc("skills", "learn", "--corpus", str(corpus), "--no-progress", "--db", db)
    assert p.returncode == 0, p.stderr
    after, before = sc("skills", "list", "--db", db), sc("skills", "--db", db, "list")
    assert after.returncode == 0 and after.stdout == before.stdout and "3 programs in the corpus" in after.stdout
    exported = tmp_path / "out.json"
    assert sc("skills", "export", str(exported), "--db", db).returncode == 0 and exported.is_file()


def test_a_trace_file_that_cannot_be_written_stops_before_any_prompt(tmp_path):
    # it used to run the first prompt, then stop the rest with "FileNotFoundError" (exit 1)
    p = sc("run", "--trace", str(tmp_path / "no" / "t.jsonl"), "Grab the apple", home=tmp_path)
    assert p.returncode == 2 and p.stdout == ""
    assert f"--trace {tmp_path / 'no' / 't.jsonl'}: the folder {tmp_path / 'no'} does not exist" in p.stderr


@pytest.mark.parametrize("junk", [
    completion("Sure! I'd be happy to help. First I will grasp the apple, then lift it."),  # prose
    completion(json.dumps({"program": "grasp_object(Apple)"})),  # the program as a string
    completion('{"program": [{"function": "grasp_object", "args": {"name": "Ap'),  # cut off
    {"id": "c1", "object": "chat.completion", "created": 0, "model": "m",
     "choices": [{"index": 0, "message": {"role": "assistant", "content": None}, "finish_reason": "length"}]},
])
def test_an_endpoint_answering_junk_runs_nothing_and_stores_nothing(tmp_path, junk):
    """A real HTTP server whose chat completions are well-formed but say no program: every try is read, found
    wanting and sent back; the world does not move and the library's corpus stays empty."""
    needs_world()
    db = tmp_path / "lib.db"
    with FakeOpenAIServer(lambda body: (200, junk)) as srv:
        p = sc("run", "--llm", "openai", "--base-url", srv.url, "--model", "m", "--json", "--max-attempts", "2",
               "--db", str(db), "Grab the apple", home=tmp_path)
        asked = len(srv.requests)
    assert p.returncode == 1, p.stderr
    (line,) = json_lines(p)
    assert line["accepted"] is False and line["expanded"] is None and asked >= 1
    assert line["error"] and "\n" not in line["error"]
    assert line["world"] == _world_initial()
    listed = sc("skills", "list", "--db", str(db))
    assert listed.returncode == 0 and "0 programs in the corpus" in listed.stdout


def test_a_model_stopped_by_the_token_cap_is_told_to_raise_max_tokens(tmp_path):
    """Small local models run into --max-tokens while repeating calls; "rephrase the request" cannot help."""
    needs_world()
    cut = completion('{"program": [{"function": "grasp_object", "args": {"name": "Apple"}}, {"function": "gra')
    cut["choices"][0]["finish_reason"] = "length"
    with FakeOpenAIServer(lambda body: (200, cut)) as srv:
        p = sc("run", "--llm", "openai", "--base-url", srv.url, "--model", "m", "--json", "--max-attempts", "2",
               "Grab the apple", home=tmp_path)
    (line,) = json_lines(p)
    assert p.returncode == 1 and line["expanded"] is None
    assert "token limit: raise --max-tokens" in line["error"], line["error"]


def test_run_in_a_scene_file_of_ones_own(tmp_path):
    from test_sim_scene_file import own_scene

    path = own_scene(tmp_path, rename={"Cube1": "RedBlock"})
    p = sc("run", "--scene", str(path), "--json", "Put the apple on the red block", home=tmp_path)
    assert p.returncode == 0, p.stderr
    (line,) = json_lines(p)
    assert line["world"]["objects"]["Apple"]["resting_on"] == "RedBlock"
    broken = tmp_path / "broken.yaml"
    broken.write_text("- not\n- a scene\n")
    p = sc("run", "--scene", str(broken), "Grab the apple", home=tmp_path)
    assert p.returncode == 2 and p.stdout == "" and f"scene file {broken}: not a scene" in p.stderr


def test_a_question_back_is_shown_as_a_question(tmp_path):
    p = sc("run", "--scene", "objects", "Grab the banana", "Grab the torch", home=tmp_path)
    out = p.stdout.splitlines()
    assert p.returncode == 1
    assert out[0].startswith("? Grab the banana") and "Which banana do you mean" in out[1]
    assert any(x.startswith("✗ Grab the torch") for x in out)
    assert "the coder did not write a program" not in p.stdout
