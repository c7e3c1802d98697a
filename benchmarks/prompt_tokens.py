"""Prompt tokens per LLM role, for a simple request and with a 10-macro library.

    .venv/bin/python benchmarks/prompt_tokens.py [--gguf PATH]

Builds the exact messages the coder (first try and a revision) and the evaluator send for a few requests in the
real scenes, and counts their tokens the way a llama.cpp server does: the GGUF's chat template, then its
tokenizer (SmolLM2-135M's by default, vocabulary only). Without llama-cpp-python it falls back to a stated
approximation (characters / 3.0, which is what SmolLM2's tokenizer gave on these prompts). Also prints the
tokens of the stable prefix (the system message), which a server's prefix cache reuses across calls.
"""

from __future__ import annotations

import argparse

from skillcomposer.agent.coder import LLMCoder
from skillcomposer.agent.evaluator import LLMEvaluator
from skillcomposer.core.roles import CoderRequest, EvalRequest
from skillcomposer.llm.fake import FakeChatModel
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param, SchemaStore
from skillcomposer.sim.world import World

CASES = [  # (scene, request, the program the evaluator judges)
    ("objects", "Grab the green cube", [Call("grasp_object", {"name": "Cube3"})]),
    ("objects", "Put the apple on the red cube", [
        Call("grasp_object", {"name": "Apple"}), Call("move_to_object", {"name": "Cube1", "offset_z": 0.1}),
        Call("release_object", {})]),
    ("feeding", "Feed me a strawberry", [
        Call("grasp_object", {"name": "Strawberry1"}), Call("move_to_object", {"name": "mouth"})]),
]

# Ten skills of the kind the learner and documenter produce (name, description, parameters, body).
_P = ParamRef
LIBRARY = [
    ("place_object_on_top", "Pick up an object and put it on top of another.", ("obj", "target"),
     [("grasp_object", {"name": _P("obj")}), ("move_to_object", {"name": _P("target"), "offset_z": 0.12}),
      ("release_object", {})]),
    ("hand_object_to_user", "Pick up an object and hold it in front of the user's mouth.", ("obj",),
     [("grasp_object", {"name": _P("obj")}), ("move_to_object", {"name": "mouth", "offset_y": 0.1})]),
    ("move_object_left", "Pick up an object and put it down 20 cm to the left.", ("obj",),
     [("grasp_object", {"name": _P("obj")}), ("move_to_position", {"x": -0.2, "y": 0, "z": 0, "relative": True}),
      ("release_object", {})]),
    ("move_object_right", "Pick up an object and put it down 20 cm to the right.", ("obj",),
     [("grasp_object", {"name": _P("obj")}), ("move_to_position", {"x": 0.2, "y": 0, "z": 0, "relative": True}),
      ("release_object", {})]),
    ("lift_object", "Pick up an object and hold it 30 cm above the table.", ("obj",),
     [("grasp_object", {"name": _P("obj"), "lift_height": 0.3})]),
    ("place_next_to", "Put an object down just to the right of another.", ("obj", "target"),
     [("grasp_object", {"name": _P("obj")}), ("move_to_object", {"name": _P("target"), "offset_x": 0.08}),
      ("release_object", {})]),
    ("bring_object_closer", "Pick up an object and put it down 15 cm closer to the user.", ("obj",),
     [("grasp_object", {"name": _P("obj")}), ("move_to_position", {"x": 0, "y": -0.15, "z": 0, "relative": True}),
      ("release_object", {})]),
    ("push_object_away", "Pick up an object and put it down 15 cm farther from the user.", ("obj",),
     [("grasp_object", {"name": _P("obj")}), ("move_to_position", {"x": 0, "y": 0.15, "z": 0, "relative": True}),
      ("release_object", {})]),
    ("drop_object_on", "Pick up an object and drop it onto another from above.", ("obj", "target"),
     [("grasp_object", {"name": _P("obj")}), ("move_to_object", {"name": _P("target"), "offset_z": 0.2}),
      ("release_object", {"lift_before_release": True})]),
    ("swap_places_helper", "Move an object to a spot 10 cm behind another.", ("obj", "target"),
     [("grasp_object", {"name": _P("obj")}), ("move_to_object", {"name": _P("target"), "offset_y": 0.1}),
      ("release_object", {})]),
]


def library_store() -> SchemaStore:
    macros = [FunctionSchema(name, desc, tuple(Param(p, "string", required=True) for p in params), "macro",
                             MacroDef(tuple(Call(f, a) for f, a in body)))
              for name, desc, params, body in LIBRARY]
    return SchemaStore().with_macros(macros)


def messages(scene_info, request, program, store):
    coder_model, ev_model = FakeChatModel([]), FakeChatModel([{"ok": True, "feedback": ""}])
    coder = LLMCoder(coder_model)
    first = coder.messages(CoderRequest(request, scene_info, store))
    revision = coder.messages(CoderRequest(request, scene_info, store, attempt=2, previous_text='{"program": []}',
                                           feedback=["the program is empty: write at least one call"]))
    LLMEvaluator(ev_model).judge(EvalRequest(request, program, scene_info, store))
    return first, revision, ev_model.calls[0]["messages"]


class Approx:
    name = "approximation: characters / 3.0"

    def count(self, msgs) -> int:
        return round(sum(len(m["content"]) + 12 for m in msgs) / 3.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gguf", default=None, help="tokenizer to count with (default: the bundled SmolLM2-135M)")
    args = ap.parse_args()
    try:
        from skillcomposer.llm.tokens import PromptTokenizer

        tok = PromptTokenizer(args.gguf)
        label = f"{tok.name} tokenizer and chat template"
    except Exception as e:  # noqa: BLE001 -- no llama-cpp-python or no GGUF: say so and approximate
        tok, label = Approx(), f"{Approx.name} ({e})"
    print(f"prompt tokens counted with {label}\n")
    print("| scene | request | library | coder | coder revision | evaluator | stable prefix (coder / evaluator) |")
    print("|---|---|---|---:|---:|---:|---:|")
    worlds = {}
    for scene, request, program in CASES:
        world = worlds.setdefault(scene, World(scene))
        info = world.get_info()
        for lib_name, store in (("empty", SchemaStore()), ("10 macros", library_store())):
            first, revision, evaluator = messages(info, request, program, store)
            print(f"| {scene} | {request} | {lib_name} | {tok.count(first)} | {tok.count(revision)} | "
                  f"{tok.count(evaluator)} | {tok.count(first[:1])} / {tok.count(evaluator[:1])} |")


if __name__ == "__main__":
    main()
