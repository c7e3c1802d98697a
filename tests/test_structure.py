"""The shape of the package: layers over the whole import graph, one error base, and the size of modules and
functions (docs/ARCHITECTURE.md states the same layers).

The import graph is read with `ast` from every module, with the imports inside functions and `TYPE_CHECKING`
blocks, and `importlib.import_module("skillcomposer....")` with a literal (or f-string) name. An import may point
only to a lower layer. The one exception the layers name is study -> ui: the study page is built on the main one.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import json
import pkgutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

import skillcomposer
from skillcomposer.core.errors import SkillComposerError

SRC = Path(skillcomposer.__file__).parent

# Bottom up. The brief's tiers are: core and program; sim and llm; agent, planner and skills; session; the faces ui,
# bench and study; cli. Within a tier the arrows that exist are given an order here, so they cannot turn into a
# circle: program sits under core (core's contracts are written in program's Call and SchemaStore), and config
# and prompts (typed settings and prompt texts, which read only the standard library, YAML and core's errors) sit
# just above them, under the model clients that read them. The package's own __init__ imports nothing.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("__init__",),
    ("program",),
    ("core",),
    ("config", "prompts"),
    ("sim", "llm"),
    ("planner",),
    ("skills",),  # skills may use the planner (the benchmark corpus is the planner's programs)
    ("agent",),  # agent may use skills (macro retrieval) and the planner (the offline roles)
    ("session",),
    ("ui", "bench"),
    ("study",),  # the one sideways edge the layers name: study -> ui; study reads bench's success checks too
    ("cli",),
)
HEAVY = ("mujoco", "gradio", "openai", "stitch_core", "numpy", "llama_cpp")
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60


@dataclass(frozen=True)
class Edge:
    source: str  # module that imports
    target: str  # module (or package) imported
    line: int
    in_function: bool

    def rooms(self) -> tuple[str, str]:
        return room(self.source), room(self.target)

    def __str__(self) -> str:
        where = " (inside a function)" if self.in_function else ""
        return f"{self.source}:{self.line} imports {self.target}{where}"


def room(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def modules(root: Path) -> dict[str, Path]:
    """Every module under root/skillcomposer by dotted name (a package by its own name)."""
    out = {}
    for path in sorted((root / "skillcomposer").rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def import_graph(root: Path) -> list[Edge]:
    """Every import of skillcomposer by a module under root (which holds the `skillcomposer` folder)."""
    edges = []
    for name, path in modules(root).items():
        is_package = path.name == "__init__.py"
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        in_function = {id(n) for f in ast.walk(tree) if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
                       for n in ast.walk(f) if n is not f}
        for node in ast.walk(tree):
            for target in _targets(node, name, is_package):
                if target == "skillcomposer" or target.startswith("skillcomposer."):
                    edges.append(Edge(name, target, node.lineno, id(node) in in_function))
    return edges


def _targets(node: ast.AST, module: str, is_package: bool) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if isinstance(node, ast.ImportFrom):
        if not node.level:
            return [node.module or ""]
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[:len(base) - (node.level - 1)]
        if node.module:
            return [".".join([*base, node.module])]
        return [".".join([*base, a.name]) for a in node.names]
    if isinstance(node, ast.Call) and _is_import_module(node.func) and node.args:
        arg = node.args[0]
        if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
            return [arg.value]
        if isinstance(arg, ast.JoinedStr) and arg.values and isinstance(arg.values[0], ast.Constant):
            return [str(arg.values[0].value).rstrip(".")]  # f"skillcomposer.sim.scenes.{scene}": its fixed part
    return []


def _is_import_module(func: ast.expr) -> bool:
    return (isinstance(func, ast.Attribute) and func.attr == "import_module") or (
        isinstance(func, ast.Name) and func.id == "import_module")


def layer_violations(edges: list[Edge], layers: tuple[tuple[str, ...], ...] = LAYERS) -> list[str]:
    """Each import between rooms that does not point to a lower layer, and each room no layer names."""
    rank = {r: i for i, tier in enumerate(layers) for r in tier}
    bad = []
    for e in edges:
        a, b = e.rooms()
        if a == b:
            continue
        if a not in rank or b not in rank:
            bad.append(f"{e}: {a if a not in rank else b} is in no layer")
        elif rank[b] >= rank[a]:
            bad.append(f"{e}: {a} -> {b} points {'sideways' if rank[a] == rank[b] else 'up'}")
    return sorted(bad)


def package_cycles(edges: list[Edge]) -> list[list[str]]:
    """Circles in the graph of rooms (packages and top-level modules), each as the rooms along it."""
    graph: dict[str, set[str]] = {}
    for e in edges:
        a, b = e.rooms()
        if a != b:
            graph.setdefault(a, set()).add(b)
    cycles, done = [], set()

    def visit(node: str, path: list[str]) -> None:
        if node in path:
            cycles.append([*path[path.index(node):], node])
            return
        if node in done:
            return
        for nxt in sorted(graph.get(node, ())):
            visit(nxt, [*path, node])
        done.add(node)

    for start in sorted(graph):
        visit(start, [])
    return cycles


# ---- the layers ----------------------------------------------------------------------------------------------

def test_every_import_points_down_and_no_rooms_form_a_circle():
    edges = import_graph(SRC.parent)
    assert len({e.source for e in edges}) > 100  # the whole package was read, not a corner of it
    assert layer_violations(edges) == []
    assert package_cycles(edges) == []


def test_the_checker_fails_on_an_added_upward_import():
    edges = import_graph(SRC.parent)
    upward = Edge("skillcomposer.sim.world", "skillcomposer.ui.page", 1, True)
    assert layer_violations([*edges, upward]) == [
        "skillcomposer.sim.world:1 imports skillcomposer.ui.page (inside a function): sim -> ui points up"]
    cycles = package_cycles([*edges, upward])
    assert cycles and all({"sim", "ui"} <= set(c) for c in cycles)  # ui reaches sim through session


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    for rel, text in {"skillcomposer/__init__.py": "", **files}.items():
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return tmp_path


def test_the_checker_reads_imports_in_functions_type_checking_and_import_module(tmp_path):
    root = _tree(tmp_path, {
        "skillcomposer/sim/__init__.py": "",
        "skillcomposer/sim/world.py": "def f():\n    from ..ui import page\n    return page\n",
        "skillcomposer/llm/__init__.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                         "    from skillcomposer.agent.loop import GenerateTestLoop\n",
        "skillcomposer/core/__init__.py": "import importlib\n\ndef g(name):\n"
                                          "    return importlib.import_module(f'skillcomposer.bench.{name}')\n",
        "skillcomposer/ui/__init__.py": "",
        "skillcomposer/ui/page.py": "from .. import session\n",
        "skillcomposer/session.py": "from .sim import world\n",
    })
    bad = layer_violations(import_graph(root))
    assert bad == [
        "skillcomposer.core:4 imports skillcomposer.bench (inside a function): core -> bench points up",
        "skillcomposer.llm:3 imports skillcomposer.agent.loop: llm -> agent points up",
        "skillcomposer.sim.world:2 imports skillcomposer.ui (inside a function): sim -> ui points up",
    ]
    assert package_cycles(import_graph(root)) == [["session", "sim", "ui", "session"]]


def test_the_checker_refuses_sideways_imports_and_rooms_in_no_layer(tmp_path):
    root = _tree(tmp_path, {
        "skillcomposer/sim/__init__.py": "from ..llm import base\n",
        "skillcomposer/llm/__init__.py": "",
        "skillcomposer/llm/base.py": "",
        "skillcomposer/extra/__init__.py": "from ..core import errors\n",
    })
    assert layer_violations(import_graph(root)) == [
        "skillcomposer.extra:1 imports skillcomposer.core: extra is in no layer",
        "skillcomposer.sim:1 imports skillcomposer.llm: sim -> llm points sideways",
    ]


def _modules_loaded_by(statement: str) -> list[str]:
    code = f"import json, sys; {statement}; print(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


@pytest.mark.parametrize("package", ["program", "core"])
def test_the_bottom_layers_are_pure(package):
    """Importing program or core loads no simulator, LLM client, UI, Stitch or other room."""
    loaded = _modules_loaded_by(f"import skillcomposer.{package}; import skillcomposer.{package}.sexpr"
                                if package == "program" else
                                "import skillcomposer.core.errors, skillcomposer.core.roles, "
                                "skillcomposer.core.world, skillcomposer.core.results")
    heavy = [m for m in loaded if m.split(".")[0] in HEAVY]
    rooms = sorted({room(m) for m in loaded if m.startswith("skillcomposer.")} - {"program", "core"})
    assert not heavy and not rooms, (heavy, rooms)
    assert "skillcomposer.program.validate" in loaded


def test_the_command_line_loads_no_simulator_or_ui_before_a_command_runs():
    """`skillcomposer ui` must choose MuJoCo's GL backend before mujoco is imported, and `--help` stays quick."""
    loaded = _modules_loaded_by("import skillcomposer.cli; skillcomposer.cli.build_parser()")
    assert not [m for m in loaded if m.split(".")[0] in ("mujoco", "gradio")]


# ---- one error base -----------------------------------------------------------------------------------------

def _all_modules():
    for info in pkgutil.walk_packages([str(SRC)], "skillcomposer."):
        yield importlib.import_module(info.name)


def test_every_exception_class_derives_from_skillcomposer_error():
    found, stray = [], []
    for mod in _all_modules():
        for name, obj in vars(mod).items():
            if inspect.isclass(obj) and issubclass(obj, BaseException) and obj.__module__ == mod.__name__:
                found.append(f"{mod.__name__}.{name}")
                if not issubclass(obj, SkillComposerError):
                    stray.append(f"{mod.__name__}.{name}")
    assert len(found) >= 20  # the walk reached the package's errors
    assert stray == []


def test_callers_that_catch_builtin_errors_still_catch_ours():
    from skillcomposer.config import ConfigError
    from skillcomposer.llm.base import LLMError
    from skillcomposer.program.expand import ExpansionError
    from skillcomposer.sim.predicates import UnknownName

    assert issubclass(ConfigError, ValueError) and issubclass(ExpansionError, ValueError)
    assert issubclass(LLMError, RuntimeError) and issubclass(UnknownName, LookupError)


# ---- size --------------------------------------------------------------------------------------------------

def test_no_module_is_over_400_lines():
    long = {name: n for name, path in modules(SRC.parent).items()
            if (n := len(path.read_text(encoding="utf-8").splitlines())) > MAX_MODULE_LINES}
    assert long == {}


def test_no_function_is_over_60_lines():
    long = {}
    for name, path in modules(SRC.parent).items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    long[f"{name}:{node.lineno} {node.name}"] = n
    assert long == {}
