"""Build the four roles for a configuration: the offline planner, or LLM roles over one chat model."""

from __future__ import annotations

import importlib

from ..config import Config, ConfigError
from ..llm import make_chat_model
from .coder import LLMCoder
from .documenter import LLMDocumenter
from .evaluator import LLMEvaluator
from .roles import Roles
from .summarizer import LLMSummarizer

OFFLINE_CLASSES = ("OfflineCoder", "OfflineEvaluator", "OfflineDocumenter", "OfflineSummarizer")


def make_roles(config: Config) -> Roles:
    """Raises ConfigError (offline planner missing) or LLMError (a local model that cannot load)."""
    if config.llm.backend == "offline":
        return offline_roles(config)
    model = make_chat_model(config.llm)
    return Roles(
        coder=LLMCoder(model, max_attempts=config.loop.max_attempts),
        evaluator=LLMEvaluator(model),
        documenter=LLMDocumenter(model),
        summarizer=LLMSummarizer(model),
    )


def offline_roles(config: Config) -> Roles:
    # Imported here so the LLM path works while the planner is absent, and so importing agent stays light.
    try:
        planner = importlib.import_module("skillcomposer.planner")
    except ImportError as e:
        raise ConfigError(f"the offline planner could not be loaded ({e}): reinstall skillcomposer, or use "
                          "--llm openai --base-url URL") from None
    make = getattr(planner, "make_roles", None)
    if callable(make):
        return make(config)
    classes = [getattr(planner, n, None) for n in OFFLINE_CLASSES]
    if all(classes):
        return Roles(*(cls() for cls in classes))
    raise ConfigError("the offline planner is not available in this build (skillcomposer.planner has no "
                      "make_roles): use --llm openai --base-url URL or --llm local")
