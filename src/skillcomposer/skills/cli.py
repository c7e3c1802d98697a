"""`skillcomposer skills ...`: list, show, export, import, delete and learn skills.

`register(subparsers)` adds the `skills` command to the top-level CLI; `main(argv)` runs it standalone.
Exit codes: 0 done, 1 the request failed (unknown skill, bad file, learning failed), 2 bad usage.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ..program.model import ParamRef
from ..program.schemas import FunctionSchema, SchemaStore, load_primitives
from ..program.validate import validate
from .corpus import Corpus, Entry, read_many
from .learner import MODES, LearnError
from .library import LibraryError, SkillLibrary


def register(subparsers: Any) -> None:
    p = subparsers.add_parser("skills", help="manage the learned skill library (list, show, learn, ...)",
                              description="Manage the skill library: learned macros over the primitives.")
    _build(p)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="skillcomposer skills", description="Manage the skill library.")
    _build(p)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    return args.func(args)


def _build(p: argparse.ArgumentParser) -> None:
    p.add_argument("--db", default=None, metavar="PATH", help="the skill library's SQLite file "
                   "(the one `skillcomposer run --db` uses)")
    sub = p.add_subparsers(dest="skills_command", metavar="ACTION")
    lst = sub.add_parser("list", help="list the skills")
    lst.add_argument("--json", action="store_true")
    show = sub.add_parser("show", help="show one skill: parameters, body, uses, history")
    show.add_argument("name")
    show.add_argument("--json", action="store_true")
    exp = sub.add_parser("export", help="write the skills to a JSON file")
    exp.add_argument("file")
    imp = sub.add_parser("import", help="add the skills of an exported JSON file (checked first)")
    imp.add_argument("file")
    dele = sub.add_parser("delete", help="delete a skill (relearning will not bring it back)")
    dele.add_argument("name")
    learn = sub.add_parser("learn", help="learn skills from a corpus file and print them",
                           description="Learn macros from a corpus: JSON lines {\"prompt\", \"program\": [calls]} "
                                       "or the seed's run CSVs (column code). With --db the programs are added "
                                       "to that library and its skills relearned; without, nothing is stored.")
    learn.add_argument("--corpus", action="append", required=True, metavar="FILE",
                       help="corpus file (.jsonl or .csv); repeat for several")
    learn.add_argument("--schemas", default=None, metavar="FILE",
                       help="primitive schemas (JSON list in OpenAI form), e.g. the seed's primitive_schemas.json")
    learn.add_argument("--mode", choices=MODES, default="sequence", help="validity mode (default sequence)")
    learn.add_argument("--max-macros", type=int, default=10)
    learn.add_argument("--json", action="store_true", help="one JSON object on stdout")
    learn.add_argument("--no-progress", action="store_true")
    table = sub.add_parser("table", help="learn on the seed's released corpora in both modes; write the table",
                           description="The results table of docs/results/skills.md: compression, macros found "
                                       "and patterns on the seed's primitive-only runs, paper and sequence mode.")
    table.add_argument("--reference", default=None, metavar="DIR",
                       help="the seed's reference folder (default ../shared/reference next to the checkout)")
    table.add_argument("--out", default=None, metavar="FILE", help="also write the Markdown table here")
    table.add_argument("--modes", default="paper,sequence", help="comma-separated validity modes")
    table.add_argument("--no-heldout", action="store_true",
                       help="leave out the held-out evaluation (learn on some runs, rewrite the others)")
    table.add_argument("--rules", action="store_true",
                       help="also the held-out figures under the alternative learning rules that were tried")
    table.add_argument("--no-benchmark", action="store_true",
                       help="leave out the corpus from our own offline benchmark (it needs the simulator)")
    for sp, fn in ((lst, _list), (show, _show), (exp, _export), (imp, _import), (dele, _delete), (learn, _learn),
                   (table, _table)):
        sp.set_defaults(func=fn)
        # `skills list --db F` as well as `skills --db F list` (the README and `run --db` put it last); SUPPRESS
        # keeps an action without it from overwriting the one given before the action
        sp.add_argument("--db", default=argparse.SUPPRESS, metavar="PATH", help="the skill library's SQLite file")
    p.set_defaults(func=_no_action)


def _no_action(args: argparse.Namespace) -> int:
    print("usage: skillcomposer skills [--db PATH] {list,show,export,import,delete,learn,table} ...",
          file=sys.stderr)
    return 2


def _open(args: argparse.Namespace, need_file: bool = True, primitives: SchemaStore | None = None
          ) -> SkillLibrary | None:
    if args.db is None and need_file:
        print("error: give --db PATH, the library file (e.g. the one used with `skillcomposer run --db`)",
              file=sys.stderr)
        return None
    if args.db is not None and need_file and not Path(args.db).exists():
        print(f"error: no library at {args.db}", file=sys.stderr)
        return None
    try:
        return SkillLibrary(args.db, primitives)
    except LibraryError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None


def _list(args: argparse.Namespace) -> int:
    lib = _open(args)
    if lib is None:
        return 2
    with lib:
        macros, uses = lib.macros(), lib.usage_counts()
        if args.json:
            print(json.dumps([_macro_json(m, uses.get(m.name, 0)) for m in macros], indent=2))
            return 0
        if not macros:
            print(f"No skills yet ({lib.corpus_size()} programs in the corpus).")
            return 0
        for m in macros:
            print(f"{m.name}({_signature(m)})  used {uses.get(m.name, 0)}x, "
                  f"{len(m.macro.body) if m.macro else 0} primitive calls: {m.description}")
        print(f"{len(macros)} skills; {lib.corpus_size()} programs in the corpus.")
    return 0


def _show(args: argparse.Namespace) -> int:
    lib = _open(args)
    if lib is None:
        return 2
    with lib:
        m = lib.macro(args.name)
        if m is None:
            names = ", ".join(x.name for x in lib.macros()) or "none"
            print(f"error: no skill called {args.name!r} (skills: {names})", file=sys.stderr)
            return 1
        uses = lib.usage_counts().get(m.name, 0)
        if args.json:
            out = _macro_json(m, uses)
            out["history"] = lib.history(m.name)
            print(json.dumps(out, indent=2))
            return 0
        print(f"{m.name}({_signature(m)})")
        print(f"  {m.description}")
        for p in m.params:
            extra = "required" if p.required else f"default {json.dumps(p.default)}"
            print(f"  - {p.name} ({p.type}, {extra}): {p.description}")
        print("  body:")
        for c in m.macro.body if m.macro else ():
            print(f"    {_call_text(c)}")
        src = m.macro.source if m.macro else {}
        print(f"  used by the coder {uses}x; in {src.get('uses', 0)} places of the corpus when learned")
        for h in lib.history(m.name):
            print(f"  history: {h['event']} {json.dumps(h['detail'])}")
    return 0


def _export(args: argparse.Namespace) -> int:
    lib = _open(args)
    if lib is None:
        return 2
    with lib:
        try:
            n = lib.export(args.file)
        except OSError as exc:
            print(f"error: cannot write {args.file}: {exc.strerror or exc}", file=sys.stderr)
            return 1
    print(f"Exported {n} skills to {args.file}.")
    return 0


def _import(args: argparse.Namespace) -> int:
    lib = _open(args, need_file=False)
    if lib is None:
        return 2
    with lib:
        try:
            names = lib.import_(args.file)
        except LibraryError as exc:
            print(f"error: nothing imported: {exc}", file=sys.stderr)
            return 1
    print(f"Imported {len(names)} skills: {', '.join(names) or 'none'}.")
    return 0


def _delete(args: argparse.Namespace) -> int:
    lib = _open(args)
    if lib is None:
        return 2
    with lib:
        try:
            lib.delete(args.name)
        except LibraryError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
    print(f"Deleted {args.name}; relearning will not bring it back.")
    return 0


def _learn(args: argparse.Namespace) -> int:
    try:
        prims = SchemaStore(load_primitives(args.schemas)) if args.schemas else SchemaStore()
    except (OSError, ValueError) as exc:
        print(f"error: cannot read schemas {args.schemas}: {exc}", file=sys.stderr)
        return 2
    missing = [f for f in args.corpus if not Path(f).is_file()]
    if missing:
        print(f"error: no such corpus file: {', '.join(missing)}", file=sys.stderr)
        return 2
    corpus = read_many(args.corpus)
    entries, unreadable = _checked(corpus, prims)
    if not entries:
        print(f"error: nothing to learn from: no usable program in {', '.join(args.corpus)}"
              + "".join(f"\n  {p}" for p in unreadable[:5]), file=sys.stderr)
        return 2
    lib = _open(args, need_file=False, primitives=prims)
    if lib is None:
        return 2
    with lib:
        before = lib.corpus_size()
        for e in entries:
            lib.add_accepted(e.prompt, e.program, None)
        try:
            report = _run_learning(lib, prims, args)
        except LearnError as exc:
            print(f"error: learning failed: {exc}", file=sys.stderr)
            return 1
        result = report.result
        macros = {m.name: m for m in lib.macros()}
        learned = [macros[n] for n in report.names if n in macros]
        uses = {s.name: m.uses for s, m in zip(learned, result.macros)}
        summary = {
            "mode": result.mode,
            "corpus": {"programs_before": before, "programs_after": lib.corpus_size(),
                       "read": len(entries), "unreadable": unreadable, "skipped": len(result.skipped),
                       "calls_before": result.calls_before, "calls_after": result.calls_after,
                       "cost_before": result.cost_before, "cost_after": result.cost_after},
            "ratio": round(result.ratio, 4),
            "call_ratio": round(result.call_ratio, 4),
            "written_ratio": round(result.written_ratio, 4),  # cost as the programs are written (no terminator)
            "seconds": round(result.seconds, 3),
            "macros": [_macro_json(m, 0) | {"uses": uses.get(m.name, 0)} for m in learned],
            "skipped": [{"index": i, "reason": r} for i, r in result.skipped],
        }
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    _print_learn(summary, learned, uses)
    return 0


def _checked(corpus: Corpus, prims: SchemaStore) -> tuple[list[Entry], list[str]]:
    """The corpus's programs that the primitives' schemas accept, and a line for each one they do not: the library
    keeps what it is given for good, so a call to an unknown function or with an unknown argument stays out."""
    entries, problems = [], list(corpus.problems)
    for e in corpus.entries:
        found = validate(e.program, prims)
        if found:
            problems.append(f"{e.source}: {found[0]}")
        else:
            entries.append(e)
    return entries, problems


def _table(args: argparse.Namespace) -> int:
    from .report import build_rows, markdown

    reference = Path(args.reference) if args.reference else _default_reference()
    if not (reference / "primitive_schemas.json").is_file():
        print(f"error: {reference} is not the seed's reference folder (no primitive_schemas.json)",
              file=sys.stderr)
        return 2
    modes = tuple(m.strip() for m in args.modes.split(",") if m.strip())
    bad = [m for m in modes if m not in MODES]
    if bad or not modes:
        print(f"error: unknown mode(s) {', '.join(bad) or '(none)'}; use {', '.join(MODES)}", file=sys.stderr)
        return 2
    def progress(what: str) -> None:
        print(f"learning: {what}", file=sys.stderr)

    rows = build_rows(reference, modes, progress=progress)
    text = markdown(rows, reference)
    held_ok = True
    if not args.no_heldout:
        from . import heldout_report as H

        splits = H.seed_splits(reference) + ([] if args.no_benchmark else H.bench_splits())
        held = []
        for sp in splits:
            progress(f"held-out: {sp.corpus} {sp.split}")
            held.append(H.evaluate_split(sp))
        study = H.rule_rows(splits, progress) if args.rules else []
        text += "\n" + H.markdown(held, study)
        held_ok = all(r.verified for r in held + study)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text, encoding="utf-8")
    print(text)
    return 0 if all(r.verified for r in rows) and held_ok else 1


def _default_reference() -> Path:
    here = Path(__file__).resolve()
    for parent in here.parents:
        candidate = parent.parent / "shared" / "reference"
        if (parent / "pyproject.toml").is_file() and candidate.is_dir():
            return candidate
    return Path.cwd().parent / "shared" / "reference"


def _run_learning(lib: SkillLibrary, prims: SchemaStore, args: argparse.Namespace):
    if args.json or args.no_progress or not sys.stderr.isatty():
        return lib.relearn(prims, None, args.mode, max_macros=args.max_macros)
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), transient=True,
                  console=_stderr_console()) as progress:
        task = progress.add_task(f"learning ({args.mode} mode)...", total=None)

        def on_step(step: Any) -> None:
            found = "no valid candidate" if step.chosen_rank is None else f"chose rank {step.chosen_rank}"
            run = f"start {step.start[0]} of {step.start[1]}, " if step.start else ""
            progress.update(task, description=f"{run}step {step.iteration + 1}: {step.candidates} candidates, "
                                              f"{found}")

        return lib.relearn(prims, None, args.mode, max_macros=args.max_macros, on_step=on_step)


def _stderr_console():
    from rich.console import Console

    return Console(stderr=True)


def _print_learn(summary: dict[str, Any], learned: list[FunctionSchema], uses: dict[str, int]) -> None:
    c = summary["corpus"]
    print(f"Corpus: {c['read']} programs read ({len(c['unreadable'])} unreadable, {c['skipped']} skipped); "
          f"library corpus {c['programs_before']} -> {c['programs_after']} programs.")
    print(f"Size: {c['calls_before']} -> {c['calls_after']} calls ({summary['call_ratio']:.2f}x); "
          f"Stitch cost {c['cost_before']} -> {c['cost_after']} ({summary['ratio']:.2f}x; as written "
          f"{summary['written_ratio']:.2f}x), "
          f"{summary['mode']} mode, {summary['seconds']:.2f} s.")
    if not learned:
        print("No valid macros found.")
    for m in learned:
        print(f"\n{m.name}({_signature(m)})  uses: {uses.get(m.name, 0)}")
        print(f"  {m.description}")
        for call in m.macro.body if m.macro else ():
            print(f"    {_call_text(call)}")
    for line in c["unreadable"][:10]:
        print(f"unreadable: {line}", file=sys.stderr)
    for item in summary["skipped"][:10]:
        print(f"skipped program {item['index']}: {item['reason']}", file=sys.stderr)


def _signature(m: FunctionSchema) -> str:
    return ", ".join(p.name if p.required else f"{p.name}={json.dumps(p.default)}" for p in m.params)


def _call_text(call: Any) -> str:
    parts = []
    for k, v in call.args.items():
        parts.append(f"{k}=<{v.name}>" if isinstance(v, ParamRef) else f"{k}={json.dumps(v)}")
    return f"{call.function}({', '.join(parts)})"


def _macro_json(m: FunctionSchema, uses: int) -> dict[str, Any]:
    return {
        "name": m.name,
        "description": m.description,
        "params": [{"name": p.name, "type": p.type, "required": p.required, "description": p.description,
                    **({"default": p.default} if p.has_default else {})} for p in m.params],
        "body": [c.to_json() for c in (m.macro.body if m.macro else ())],
        "uses": uses,
    }
