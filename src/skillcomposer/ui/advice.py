"""What the page suggests: per scene, the requests to try and the camera view to start in (ui/scenes.yaml);
per reply that ran nothing, or failed, its heading and what to try next.

A coder that asks a question or declines has not failed, so its reply is not headed "Something went wrong"; the
suggestion names this scene's own objects (a new user in Feeding has no Cube1 to name) and the buttons that undo
or reset, since the chat only takes requests for the arm.
"""

from __future__ import annotations

import functools
import re
from importlib import resources
from typing import Any

import yaml

WENT_WRONG = "Something went wrong."
NOT_DONE = "Not done."
ASKED = "A question first:"
MAX_NAMES = 16  # a longer list buries the suggestion (Feeding has 14 objects)
DEFAULT_VIEW = "front"

# A sentence that ends in a question mark: "Which banana do you mean: Banana2 or Banana1? (I understood ...)".
# A quoted '...?' inside a refusal is the user's own text, not a question back.
_QUESTION_END = re.compile(r"\?(\s|$)")


@functools.cache
def _scenes() -> dict[str, dict[str, Any]]:
    text = resources.files("skillcomposer.ui").joinpath("scenes.yaml").read_text(encoding="utf-8")
    return yaml.safe_load(text)


def examples(scene: str) -> list[str]:
    """The requests the page offers to try in `scene` (ui/scenes.yaml; none for a scene it does not list)."""
    return list(_scenes().get(scene, {}).get("examples", ()))


def view_for(scene: str | None) -> str:
    """The camera preset a tab starts in for `scene` (ui/scenes.yaml), "front" where it names none."""
    return str(_scenes().get(scene or "", {}).get("view", DEFAULT_VIEW))


def is_question(text: str | None) -> bool:
    return bool(text) and _QUESTION_END.search(text.strip()) is not None


def object_names(world: Any) -> list[str]:
    """The scene's object names, those the arm can pick up first (the example names the first), else in the
    world's own order; empty when the world cannot say."""
    try:
        info = world.get_info() if hasattr(world, "get_info") else None
        if info is not None:
            objs = info.get("objects", [])
            return [o["name"] for o in objs if o.get("graspable", True)] + [
                o["name"] for o in objs if not o.get("graspable", True)]
        return list(world.state().get("objects", {}))
    except Exception:  # noqa: BLE001 -- advice must never turn a reply into a crash
        return []


def refusal_reply(prompt: str, refusal: str, names: list[str]) -> tuple[str, str, str]:
    """(title, text, what to try) for a turn whose coder asked or declined instead of writing a program."""
    if is_question(refusal):
        return ASKED, refusal, "answer the question in your next message"
    return NOT_DONE, f"No program was written: {refusal}", rephrase_tip(prompt, names)


def rephrase_tip(prompt: str, names: list[str]) -> str:
    more = len(names) - MAX_NAMES
    listed = ", ".join(names[:MAX_NAMES]) + (f" and {more} more" if more > 0 else "")
    example = f"e.g. “pick up the {names[0]}”" if names else "e.g. “pick up the apple”"
    if prompt.rstrip().endswith("?"):
        here = f" The objects here: {listed}." if names else ""
        return (f"the robot carries out requests and does not answer questions.{here} Ask for an action, "
                f"{example}")
    here = f" (objects here: {listed})" if names else ""
    return (f"say what to do with which object, {example}{here}, or split the request into smaller steps; "
            "to take back the last program press “Undo last program”, to start over “Reset scene”")


def failure_tip(res: Any, names: list[str]) -> str:
    """What to try after a turn whose coder wrote programs but none was accepted, or one that failed running."""
    if res.llm_error:
        return "check the LLM settings (address, model, key), or switch to the offline planner in Settings"
    if res.executed:
        return "press “Undo last program” to put the scene back, then ask for something smaller or more precise"
    if res.attempts > 1:
        named = f" (e.g. {names[0]})" if names else ""
        return f"nothing was executed; name the objects as the scene does{named} or split the request into steps"
    return "nothing was executed; rephrase the request"
