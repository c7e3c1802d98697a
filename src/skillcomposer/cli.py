"""`skillcomposer` command line: `run` lives here; `skills`, `ui`, `bench` and `study` are registered by their
rooms.

A room's `cli.register(subparsers)` adds its parser and sets `func=handler`, where `handler(args) -> int` is the
exit code. This module is the top of the layers and the one place that wires faces together (the study page that
`ui --study` serves). A room that fails to import fails the whole command line, loudly.
Exit codes: 0 all prompts accepted, 1 some prompt was not, 2 bad usage or configuration. No tracebacks unless
SKILLCOMPOSER_DEBUG=1.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from pathlib import Path
from typing import Any

from .bench import cli as bench_cli
from .config import (
    SCENES,
    VARIANTS,
    ConfigError,
    add_llm_arguments,
    config_from_args,
    file_path_problem,
    scene_arg,
)
from .core.errors import UsageError
from .llm.base import LLMError
from .skills import cli as skills_cli
from .study import cli as study_cli
from .ui import cli as ui_cli
from .ui.advice import is_question


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="skillcomposer", description="Natural-language robot programming that "
                                "learns reusable skills (MuJoCo simulation).")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    run = sub.add_parser("run", help="run prompts in one session and print the results",
                         description="Run the prompts in order in one session (one world, one library).")
    run.add_argument("--scene", type=scene_arg, default=None, metavar="{" + ",".join(SCENES) + "} or FILE.yaml",
                     help="scene (default objects), or a scene file of your own in the format of "
                          "src/skillcomposer/sim/scenes/objects.yaml")
    run.add_argument("--variant", choices=tuple(VARIANTS), default=None,
                     help="ablation system: coder, coder+eval, coder+stitch or full (default)")
    run.add_argument("--db", default=None, help="skill library SQLite file (persists between runs)")
    run.add_argument("--seed", type=int, default=None, help="scene seed (default 0)")
    run.add_argument("--json", action="store_true", help="one JSON object per prompt on stdout")
    run.add_argument("--trace", default=None, metavar="FILE", help="append every attempt's trace (JSON lines)")
    add_llm_arguments(run)
    run.add_argument("prompts", nargs="+", metavar="PROMPT")
    run.set_defaults(func=cmd_run)
    skills_cli.register(sub)
    ui_cli.register(sub, study_loader=study_cli.study_loader)
    bench_cli.register(sub)
    study_cli.register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:  # no command given: argparse leaves func unset
        parser.print_help(sys.stderr)
        return 2
    try:
        code = args.func(args)
    except (ConfigError, UsageError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # noqa: BLE001 -- the promise is one line, never a traceback
        if os.environ.get("SKILLCOMPOSER_DEBUG"):
            traceback.print_exc()
        print(f"error: {type(e).__name__}: {_one_line(e)} (set SKILLCOMPOSER_DEBUG=1 for details)",
              file=sys.stderr)
        return 1
    return int(code or 0)


# ---- run ---------------------------------------------------------------------------------------------------

def cmd_run(args: argparse.Namespace) -> int:
    # Importing the session loads the simulator, which fixes MuJoCo's GL backend; `ui` must choose it first.
    from .session import Session

    config = config_from_args(args)
    if args.trace:
        _check_trace(args.trace)
    ui = _Progress(enabled=not args.json)
    if config.llm.backend == "offline":
        ui.note("using the offline planner (no LLM configured; use --llm openai --base-url URL or --llm local "
                "for a model)")
    else:
        ui.note(f"using {config.llm.label}")
    try:
        session = Session(config)
    except LLMError as e:
        raise ConfigError(str(e)) from None

    codes = []
    llm_down: str | None = None
    for prompt in args.prompts:
        if llm_down is not None:
            line = _skipped(prompt, llm_down, session)
            codes.append(False)
            _emit(args, ui, line, None)
            continue
        with ui.status(prompt) as on_event:
            res = session.handle(prompt, on_event=on_event)
        codes.append(res.accepted)
        if res.llm_error:
            llm_down = res.error
        _emit(args, ui, res.to_json(), res)
        if args.trace:
            _append_trace(args.trace, res)
    return 0 if all(codes) else 1


def _skipped(prompt: str, why: str | None, session) -> dict[str, Any]:
    return {"prompt": prompt, "accepted": False, "attempts": 0, "program": None, "expanded": None,
            "skills_used": [], "summary": "", "error": f"skipped: the LLM endpoint failed on an earlier prompt "
            f"({why})", "timings": {}, "tokens": {"prompt": 0, "completion": 0}, "learned": [], "notes": [],
            "world": session.world.state()}


def _emit(args, ui: _Progress, line: dict[str, Any], res) -> None:
    if args.json:
        sys.stdout.write(json.dumps(line, default=_json_default) + "\n")
        sys.stdout.flush()
    else:
        ui.result(line, res)


def _check_trace(path: str) -> None:
    """Before anything runs: a trace file that cannot be written would otherwise stop the prompts after the first."""
    problem = file_path_problem(path, "--trace", "trace.jsonl")
    if problem is not None:
        raise UsageError(problem)
    p = Path(path).expanduser()
    if not os.access(p if p.exists() else p.parent, os.W_OK):
        raise UsageError(f"--trace {path}: cannot write there")


def _append_trace(path: str, res) -> None:
    with open(path, "a", encoding="utf-8") as fh:
        fh.write(json.dumps({"prompt": res.prompt, "attempts": [a.to_json() for a in res.trace]},
                            default=_json_default) + "\n")


def _json_default(o: Any) -> Any:
    # numpy scalars and arrays from the simulator
    if hasattr(o, "tolist"):
        return o.tolist()
    if hasattr(o, "to_json"):
        return o.to_json()
    return str(o)


def _one_line(e: BaseException) -> str:
    return " ".join(str(e).split())[:300] or type(e).__name__


class _Progress:
    """Rich status on stderr and readable results on stdout; silent when --json."""

    def __init__(self, enabled: bool):
        self.enabled = enabled
        if enabled:
            from rich.console import Console

            self.err = Console(stderr=True, soft_wrap=True)
            self.out = Console(soft_wrap=True)

    def note(self, text: str) -> None:
        if self.enabled:
            self.err.print(f"[dim]{text}[/dim]")

    def status(self, prompt: str):
        return _Status(self, prompt)

    def result(self, line: dict[str, Any], res) -> None:
        out = self.out
        refusal = getattr(res, "refusal", None)  # a question back or a refusal: no program, not a failure
        asked = is_question(refusal)
        mark = "[green]✓[/green]" if line["accepted"] else "[yellow]?[/yellow]" if asked else "[red]✗[/red]"
        out.print(f"{mark} [bold]{_esc(line['prompt'])}[/bold]  ({line['attempts']} attempt"
                  f"{'s' if line['attempts'] != 1 else ''})")
        used = set(line.get("skills_used") or [])
        for i, c in enumerate(line.get("program") or []):
            args = ", ".join(f"{k}={json.dumps(v)}" for k, v in c["args"].items())
            tag = " [magenta]\\[skill][/magenta]" if c["function"] in used else ""
            out.print(f"   {i + 1}. {_esc(c['function'])}({_esc(args)}){tag}")
        summary, error = line.get("summary") or "", line.get("error") or ""
        if refusal:  # the coder's own words; "the coder did not write a program: ..." says it twice
            out.print(f"   {_esc(refusal)}" if asked else f"   [red]{_esc(refusal)}[/red]")
        else:
            if summary and summary not in error:  # a give-up is already the error's text
                out.print(f"   {_esc(summary)}")
            if error:
                out.print(f"   [red]{_esc(error)}[/red]")
        for note in line.get("notes") or []:
            out.print(f"   [yellow]{_esc(note)}[/yellow]")
        for name in line.get("learned") or []:
            out.print(f"   [magenta]learned a new skill: {_esc(name)}[/magenta]")


class _Status:
    def __init__(self, progress: _Progress, prompt: str):
        self.p = progress
        self.prompt = prompt
        self._status = None

    def __enter__(self):
        if not self.p.enabled:
            return lambda ev: None
        self._status = self.p.err.status(f"{_esc(self.prompt)}: starting")
        self._status.__enter__()
        return lambda ev: self._status.update(f"{_esc(self.prompt)}: {_esc(str(ev))}")

    def __exit__(self, *exc):
        if self._status is not None:
            self._status.__exit__(*exc)
        return False


def _esc(text: str) -> str:
    from rich.markup import escape

    return escape(str(text))


if __name__ == "__main__":  # python -m skillcomposer.cli
    sys.exit(main())
