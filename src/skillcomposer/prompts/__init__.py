"""Prompt templates as data files (YAML). Placeholders use string.Template's $name syntax, so JSON braces in
the templates need no escaping."""

from __future__ import annotations

from importlib import resources
from string import Template

import yaml


def load_prompt(name: str) -> dict[str, str]:
    """The templates of one role (coder, evaluator, documenter, summarizer) by key."""
    data = load_data(name)
    if not isinstance(data, dict) or not all(isinstance(v, str) for v in data.values()):
        raise ValueError(f"prompt file {name}.yaml must map names to template strings")
    return data


def load_data(name: str):
    """Any YAML file of this package (e.g. functions.yaml: how the prompts show functions)."""
    return yaml.safe_load(resources.files(__name__).joinpath(f"{name}.yaml").read_text(encoding="utf-8"))


def render(template: str, **values: object) -> str:
    return Template(template).substitute({k: str(v) for k, v in values.items()}).strip()
