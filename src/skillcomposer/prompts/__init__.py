"""Prompt templates as data files (YAML). Placeholders use string.Template's $name syntax, so JSON braces in
the templates need no escaping."""

from __future__ import annotations

from importlib import resources
from string import Template

import yaml


def load_prompt(name: str) -> dict[str, str]:
    """The templates of one role (coder, evaluator, documenter, summarizer) by key."""
    text = resources.files(__name__).joinpath(f"{name}.yaml").read_text(encoding="utf-8")
    data = yaml.safe_load(text)
    if not isinstance(data, dict) or not all(isinstance(v, str) for v in data.values()):
        raise ValueError(f"prompt file {name}.yaml must map names to template strings")
    return data


def render(template: str, **values: object) -> str:
    return Template(template).substitute({k: str(v) for k, v in values.items()}).strip()
