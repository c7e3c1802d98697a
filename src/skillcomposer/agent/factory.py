"""Build the four roles for a configuration: the offline planner, or LLM roles over one chat model."""

from __future__ import annotations

from ..config import Config
from ..core.roles import Roles
from ..llm import make_chat_model
from ..planner import make_roles as offline_roles
from .coder import LLMCoder
from .documenter import LLMDocumenter
from .evaluator import LLMEvaluator
from .summarizer import LLMSummarizer


def make_roles(config: Config) -> Roles:
    """Raises LLMError when a local model cannot load."""
    if config.llm.backend == "offline":
        return offline_roles(config)
    model = make_chat_model(config.llm)
    return Roles(
        coder=LLMCoder(model, max_attempts=config.loop.max_attempts),
        evaluator=LLMEvaluator(model),
        documenter=LLMDocumenter(model),
        summarizer=LLMSummarizer(model),
    )
