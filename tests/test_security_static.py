"""The package never evaluates, executes or unpickles text that came from a model or a file.

This reads the source with the `ast` module (not a text grep) so comments and strings that merely mention the
names do not count, and aliased imports do.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "skillcomposer"
FORBIDDEN_CALLS = {"eval", "exec", "compile", "__import__"}
FORBIDDEN_MODULES = {"pickle", "cPickle", "dill", "shelve", "marshal", "cloudpickle"}


def _sources() -> list[Path]:
    files = sorted(PACKAGE.rglob("*.py"))
    assert files, f"no sources under {PACKAGE}"
    return files


@pytest.mark.parametrize("path", _sources(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_dynamic_code_or_unpickling(path: Path) -> None:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    problems = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            fn = node.func
            name = fn.id if isinstance(fn, ast.Name) else fn.attr if isinstance(fn, ast.Attribute) else None
            if isinstance(fn, ast.Name) and name in FORBIDDEN_CALLS:
                problems.append(f"line {node.lineno}: call to {name}()")
            if name == "load" and isinstance(fn, ast.Attribute) and getattr(fn.value, "id", "") == "yaml":
                loader = {k.arg: k.value for k in node.keywords}.get("Loader")
                if loader is None or "Safe" not in ast.unparse(loader):
                    problems.append(f"line {node.lineno}: yaml.load without a safe loader (use yaml.safe_load)")
            if any(k.arg == "shell" and isinstance(k.value, ast.Constant) and k.value.value for k in node.keywords):
                problems.append(f"line {node.lineno}: subprocess with shell=True")
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            mods = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
            for m in mods:
                if m.split(".")[0] in FORBIDDEN_MODULES:
                    problems.append(f"line {node.lineno}: imports {m}")
    assert not problems, f"{path.relative_to(PACKAGE)}: " + "; ".join(problems)
