"""End to end through a real llama.cpp server (llama_cpp.server) serving the bundled SmolLM2-135M GGUF:
`skillcomposer run --llm openai --base-url http://127.0.0.1:PORT/v1`. Whatever the tiny model writes, the
system either executes a valid program or reports a clear error; it never crashes or executes an invalid one."""

import json
import os
import subprocess
import sys
import time
import urllib.request

import pytest

pytestmark = pytest.mark.integration

llama_cpp = pytest.importorskip("llama_cpp", reason="llama-cpp-python (the [local] extra) is not installed")
pytest.importorskip("llama_cpp.server", reason="llama-cpp-python was installed without its [server] extra")

from http_fakes import free_port

STARTUP_S = 180  # bound on waiting for the server, not a speed assertion


def _gguf():
    from skillcomposer.llm.base import LLMError
    from skillcomposer.llm.local_backend import default_gguf

    try:
        return default_gguf()
    except LLMError as e:
        pytest.skip(f"the SmolLM2 GGUF is not available: {e}")


@pytest.fixture(scope="module")
def llama_server(tmp_path_factory):
    port = free_port()
    log = tmp_path_factory.mktemp("llama") / "server.log"
    with open(log, "w") as fh:
        proc = subprocess.Popen(
            [sys.executable, "-m", "llama_cpp.server", "--model", str(_gguf()), "--host", "127.0.0.1",
             "--port", str(port), "--n_ctx", "4096", "--seed", "0",
             # both cores: the test process only waits; the RAM cache lets a revision reuse the shared prefix
             "--n_threads", "2", "--n_threads_batch", "2", "--cache", "true"],
            stdout=fh, stderr=subprocess.STDOUT)
        url = f"http://127.0.0.1:{port}/v1"
        try:
            _wait_until_up(proc, url, log)
            yield url
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def _wait_until_up(proc, url, log):
    deadline = time.monotonic() + STARTUP_S
    while True:
        if proc.poll() is not None:
            pytest.fail(f"llama_cpp.server exited with {proc.returncode}: {log.read_text()[-800:]}")
        try:
            with urllib.request.urlopen(f"{url}/models", timeout=2) as r:
                if r.status == 200 and json.load(r).get("data"):
                    return
        except OSError:
            pass
        if time.monotonic() > deadline:
            pytest.fail(f"llama_cpp.server did not come up in {STARTUP_S} s: {log.read_text()[-800:]}")
        time.sleep(0.5)


def test_tiny_model_through_openai_backend_end_to_end(llama_server, tmp_path):
    # Coder only (the evaluator's LLM path is unit-tested): on these 2 cores a 1,500-token prompt is most of the
    # cost, and two coder tries exercise the revision turn against the real server.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SKILLCOMPOSER_", "OPENAI_"))}
    env["HOME"] = str(tmp_path)
    trace = tmp_path / "trace.jsonl"
    p = subprocess.run(
        [sys.executable, "-m", "skillcomposer.cli", "run", "--llm", "openai", "--base-url", llama_server,
         "--json", "--scene", "objects", "--variant", "coder", "--max-attempts", "2", "--max-tokens", "128",
         "--timeout", "600", "--trace", str(trace), "Grab the green cube"],
        capture_output=True, text=True, env=env, timeout=1800, check=False)
    assert "Traceback" not in p.stderr + p.stdout, p.stderr[-2000:]
    assert p.returncode in (0, 1), p.stderr[-2000:]
    lines = [json.loads(x) for x in p.stdout.splitlines() if x.strip()]
    assert len(lines) == 1
    line = lines[0]
    assert line["prompt"] == "Grab the green cube" and 1 <= line["attempts"] <= 2
    assert (p.returncode == 0) == line["accepted"]
    assert line["tokens"]["prompt"] > 0  # the server was really asked

    from skillcomposer.program.model import program_from_json
    from skillcomposer.program.schemas import SchemaStore
    from skillcomposer.program.validate import validate
    from skillcomposer.sim.world import World

    if line["accepted"]:
        program = program_from_json(line["program"])
        assert validate(program, SchemaStore(), World("objects").facts()) == []
        assert line["error"] is None
    else:
        assert line["error"] and "\n" not in line["error"]
        # nothing invalid ran: the world is as it started
        assert line["world"] == json.loads(json.dumps(World("objects").state()))
    attempts = json.loads(trace.read_text().splitlines()[0])["attempts"]
    assert attempts and all(a["raw_text"] is not None for a in attempts)
    # llama-cpp-python's server refuses the json_schema type and takes json_object with the schema
    assert all(a["modes"]["coder"] in ("json_schema", "json_object") for a in attempts), attempts[0]["modes"]
    print(f"\naccepted={line['accepted']} attempts={line['attempts']} timings={line['timings']} "
          f"tokens={line['tokens']} error={line['error']}")


def _conforms(value, schema) -> bool:
    """`value` against the subset of JSON Schema the roles send (type, const, enum, anyOf, properties, required,
    additionalProperties, items, maxItems): enough to check a server's constrained answer without a library."""
    if "const" in schema and value != schema["const"]:
        return False
    if "enum" in schema and value not in schema["enum"]:
        return False
    if "anyOf" in schema and not any(_conforms(value, s) for s in schema["anyOf"]):
        return False
    types = schema.get("type")
    if types is not None:
        names = types if isinstance(types, list) else [types]
        py = {"object": dict, "array": list, "string": str, "boolean": bool, "null": type(None),
              "number": (int, float), "integer": int}
        if not any(isinstance(value, py[t]) and not (t in ("number", "integer") and isinstance(value, bool))
                   for t in names):
            return False
    if isinstance(value, dict) and "properties" in schema:
        props = schema["properties"]
        if any(k not in value for k in schema.get("required", [])):
            return False
        if schema.get("additionalProperties") is False and any(k not in props for k in value):
            return False
        if not all(_conforms(v, props[k]) for k, v in value.items() if k in props):
            return False
    too_long = isinstance(value, list) and len(value) > schema.get("maxItems", len(value))
    return not too_long and not (isinstance(value, list) and "items" in schema
                                 and not all(_conforms(v, schema["items"]) for v in value))


def test_structured_output_against_the_real_server(llama_server):
    """The coder's and the evaluator's schemas go to llama.cpp server as response_format; whatever the tiny model
    means, its answers are JSON that follows them (function and argument names from the primitives, object
    names from the scene)."""
    from skillcomposer.agent.coder import LLMCoder
    from skillcomposer.agent.context import program_json_schema
    from skillcomposer.agent.evaluator import VERDICT_SCHEMA, LLMEvaluator
    from skillcomposer.config import LLMSettings
    from skillcomposer.core.roles import CoderRequest, EvalRequest
    from skillcomposer.llm.openai_backend import OpenAIChatModel
    from skillcomposer.program.model import Call
    from skillcomposer.program.schemas import SchemaStore
    from skillcomposer.sim.world import World

    info = World("objects").get_info()
    model = OpenAIChatModel(LLMSettings(backend="openai", base_url=llama_server, max_tokens=512, timeout=600,
                                        max_retries=0))
    # The real coder messages and schema, with the program bound to 3 calls so that the answer ends well inside
    # max_tokens (a tiny model otherwise repeats calls up to the schema's 24 and is cut off mid-string).
    msgs = LLMCoder(model).messages(CoderRequest("Grab the green cube", info, SchemaStore()))
    schema = program_json_schema(SchemaStore(), info)
    schema["properties"]["program"]["maxItems"] = 3
    reply = model.chat(msgs, json_schema=schema)
    verdict = LLMEvaluator(model).judge(EvalRequest("Grab the green cube", [Call("grasp_object", {"name": "Cube3"})],
                                                    info, SchemaStore()))
    print(f"\ncoder mode={reply.mode} text={reply.text!r}\nevaluator mode={verdict.mode} text={verdict.raw!r}")
    assert reply.mode in ("json_schema", "json_object") and verdict.mode == reply.mode
    assert _conforms(json.loads(reply.text), schema), reply.text
    assert _conforms(json.loads(verdict.raw), VERDICT_SCHEMA), verdict.raw
