"""`skillcomposer bench ...`: run the ablation benchmark, or set the seed's released runs beside ours."""

from __future__ import annotations

import argparse
import json
import os
import shlex
import signal
import sys
import time
from pathlib import Path

from ..config import VARIANTS, ConfigError, add_llm_arguments, load_config
from .episodes import EpisodeLog
from .reference import default_reference_dir, load_reference
from .suite import SCENES, load_suite


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "bench", help="run the paper's ablation benchmark (40 prompts, 4 systems) with automatic success checks",
        description="Run the seed's 40 prompts in order per scene (learning accumulates), for each variant in a "
                    "fresh skill library, score each episode with its success check, and write episodes.jsonl, "
                    "traces, table.md and macros.png to --out.")
    p.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated: coder,coder+eval,"
                   "coder+stitch,full (default: all four)")
    p.add_argument("--scenes", default=",".join(SCENES), help="comma-separated: objects,feeding (default both)")
    p.add_argument("--runs", type=int, default=1, help="runs per variant and scene (the paper: 5)")
    p.add_argument("--jobs", type=int, default=1, help="worker processes; one per (variant, scene, run) (with "
                   "--backend ray and no --ray-address: the local Ray instance's CPUs)")
    p.add_argument("--backend", choices=("pool", "ray"), default="pool",
                   help="pool: local worker processes (default); ray: each sequence a Ray task (the cluster extra)")
    p.add_argument("--ray-address", default=None, metavar="ADDR",
                   help="with --backend ray: join this cluster (e.g. auto, ray://head:10001) instead of starting "
                        "a local instance; --out must then be on a filesystem every node mounts at that path")
    p.add_argument("--out", default="bench-out", help="output directory (default ./bench-out)")
    p.add_argument("--resume", action="store_true", help="continue an interrupted run in --out, skipping "
                   "recorded episodes")
    p.add_argument("--prompts", default=None, help="only these prompt ids, e.g. 1,2,21 (smoke runs)")
    p.add_argument("--single-shot-baselines", action="store_true",
                   help="evaluator-off variants get one attempt and no dry run (the paper's Coder baselines "
                        "had no generate-test loop)")
    p.add_argument("--compare-reference", action="store_true",
                   help="report the seed's released runs beside ours (with --out holding a finished run, or "
                        "alone) instead of running")
    p.add_argument("--rescore", action="store_true",
                   help="score the episodes recorded in --out again from their traces with the current checks, "
                        "and rewrite table.md and macros.png (runs nothing)")
    p.add_argument("--replay-reference", default=None, metavar="SYSTEMS",
                   help="replay the seed's released programs (coder: its none_* runs, coder+eval: its eval_* "
                        "runs; comma-separated for both) through our session, mapped into our frame, and score "
                        "them with our checks; writes replay.md (beside the paper's Table 1) and table.md to --out")
    p.add_argument("--reference", default=None, help="the seed's reference folder (default ../shared/reference)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_llm_arguments(p)
    p.set_defaults(func=cmd_bench)


def _csv(text: str, allowed: tuple[str, ...], what: str) -> tuple[str, ...]:
    items = tuple(x.strip() for x in text.split(",") if x.strip())
    bad = [x for x in items if x not in allowed]
    if bad or not items:
        raise ConfigError(f"--{what}: unknown {', '.join(bad) or 'empty list'}; choose from {', '.join(allowed)}")
    return items


def _flags(args: argparse.Namespace) -> dict:
    return {k: getattr(args, k, None) for k in (
        "llm", "model", "base_url", "gguf_path", "timeout", "max_tokens", "max_attempts", "dry_run", "structured",
        "second_run")} | {
        # The ablation is the paper's: an evaluator objection blocks unless --evaluator lenient is asked for.
        "evaluator_policy": getattr(args, "evaluator_policy", None) or "strict"}


def cmd_bench(args: argparse.Namespace) -> int:
    suite = load_suite()
    out = Path(args.out)
    ref_dir = Path(args.reference) if args.reference else default_reference_dir()
    if args.compare_reference:
        return _cmd_compare(out, suite, ref_dir)
    if args.replay_reference:
        return _cmd_replay(args, suite, out, ref_dir)
    if args.rescore:
        return _cmd_rescore(out, suite, ref_dir)
    return _cmd_run(args, suite, out, ref_dir)


def _cmd_compare(out: Path, suite, ref_dir: Path) -> int:
    """The seed's released runs beside ours (a finished run in `out`, or none): nothing runs."""
    from .report import compare_table

    if not (ref_dir / "runs").is_dir():
        print(f"skipped: the seed's reference runs are not at {ref_dir / 'runs'} (pass --reference DIR)",
              file=sys.stderr)
        return 0
    ref = load_reference(ref_dir, suite)
    log = EpisodeLog(out / "episodes.jsonl")
    episodes = log.load() if log.path.exists() else []
    sys.stdout.write(compare_table(suite, ref, episodes or None))
    used = "; ".join(f"{k}: {len(v)} runs" for k, v in ref.files.items())
    print(f"\nseed runs read from {ref_dir / 'runs'} ({used}); ours: "
          f"{f'{len(episodes)} episodes from {log.path}' if episodes else 'none (no --out run found)'}",
          file=sys.stderr)
    if ref.unmatched_prompts:
        print(f"seed rows with prompts not in the suite, left out: {ref.unmatched_prompts}", file=sys.stderr)
    return 0


def _cmd_rescore(out: Path, suite, ref_dir: Path) -> int:
    """Score the recorded episodes again from their traces with the current checks; rewrite the reports."""
    from .report import write_results
    from .rescore import rescore

    if not (out / "episodes.jsonl").exists():
        raise ConfigError(f"nothing to rescore: {out / 'episodes.jsonl'} does not exist")
    n, changed = rescore(out)
    episodes = EpisodeLog(out / "episodes.jsonl").load()
    written = write_results(out, suite, episodes, _command(), ref=_reference_or_none(ref_dir, suite),
                            note="Success rescored from the traces with the current checks.")
    print(f"bench: rescored {n} episodes, {changed} changed verdict; success "
          f"{sum(e.success for e in episodes)}/{n}; wrote {', '.join(str(w) for w in written)}", file=sys.stderr)
    return 0


def _cmd_run(args: argparse.Namespace, suite, out: Path, ref_dir: Path) -> int:
    """The ablation itself: every (variant, scene, run) sequence, then the reports."""
    from .report import write_results
    from .runner import BenchPlan

    variants = _csv(args.variants, tuple(VARIANTS), "variants")
    scenes = _csv(args.scenes, SCENES, "scenes")
    if args.runs < 1 or args.jobs < 1:
        raise ConfigError("--runs and --jobs must be at least 1")
    ids = _prompt_ids(args.prompts, suite)
    flags = _flags(args)
    config = load_config(flags, config_path=args.config_path)  # fail fast on bad settings, before any worker
    plan = BenchPlan(out=out, variants=variants, scenes=scenes, runs=args.runs, flags=flags,
                     config_path=args.config_path, prompt_ids=ids, single_shot_baselines=args.single_shot_baselines)
    total = sum(len(plan.prompts(s.scene)) for s in plan.sequences())
    command = _command()
    print(f"bench: {len(plan.sequences())} sequences, {total} episodes, coder {config.llm.label}, "
          f"{args.jobs} job(s), {args.backend} backend -> {out}", file=sys.stderr)
    load0, started = os.getloadavg(), time.strftime("%Y-%m-%d %H:%M:%S %Z")
    stats = _run_guarded(plan, args, total, out)
    episodes = [e for e in EpisodeLog(out / "episodes.jsonl").load()
                if e.variant in variants and e.scene in scenes and e.run <= args.runs
                and (ids is None or e.prompt_id in ids)]
    written = write_results(out, suite, episodes, command, ref=_reference_or_none(ref_dir, suite))
    ok = sum(e.success for e in episodes)
    cpu = sum(float(e.extra.get("cpu_s", 0.0)) for e in episodes)
    _append_run_record(out, {"command": command, "started": started, "jobs": args.jobs, "backend": args.backend,
                             **stats,
                             "episodes_cpu_s": round(cpu, 2), "loadavg_start": load0, "loadavg_end": os.getloadavg(),
                             "cpus": os.cpu_count()})
    print(f"bench: {stats['recorded']} episodes run, {stats['skipped']} skipped as done, "
          f"{stats['wall_s']:.1f} s wall ({cpu:.1f} s CPU in turns, all episodes); success {ok}/{len(episodes)}; wrote "
          f"{', '.join(str(w) for w in written)}", file=sys.stderr)
    return 0


def _run_guarded(plan, args: argparse.Namespace, total: int, out: Path, factory=None) -> dict:
    """Run the plan; a kill stops the workers too (as Ctrl-C does), and an interrupt keeps what was recorded."""
    previous = signal.signal(signal.SIGTERM, _sigterm)
    try:
        return _run_with_progress(plan, args, total, factory=factory)
    except FileExistsError as e:
        raise ConfigError(str(e)) from None
    except KeyboardInterrupt:
        print(f"bench: interrupted; the recorded episodes are kept, continue with --resume --out {out}",
              file=sys.stderr)
        raise
    finally:
        signal.signal(signal.SIGTERM, previous)


def _reference_or_none(ref_dir: Path, suite):
    return load_reference(ref_dir, suite) if (ref_dir / "runs").is_dir() else None


def _prompt_ids(text: str | None, suite) -> tuple[int, ...] | None:
    if not text:
        return None
    try:
        ids = tuple(int(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise ConfigError(f"--prompts must be comma-separated prompt numbers, got {text!r}") from None
    known = {p.id for p in suite.prompts}
    if not ids or set(ids) - known:
        raise ConfigError(f"--prompts: unknown prompt ids {sorted(set(ids) - known)}; they run 1-40")
    return ids


def _cmd_replay(args: argparse.Namespace, suite, out: Path, ref_dir: Path) -> int:
    """Run the seed's released programs through our session (bench/replay.py) and report them."""
    from .replay import ReplayFactory, missing_rows, replay_plan
    from .replay_report import write_replay_report
    from .report import write_results

    if not (ref_dir / "runs").is_dir():
        raise ConfigError(f"--replay-reference needs the seed's released runs, not found at {ref_dir / 'runs'} "
                          "(pass --reference DIR)")
    systems = _csv(args.replay_reference, ("coder", "coder+eval"), "replay-reference")
    scenes = _csv(args.scenes, SCENES, "scenes")
    if args.jobs < 1:
        raise ConfigError("--jobs must be at least 1")
    plan = replay_plan(out, systems, scenes, prompt_ids=_prompt_ids(args.prompts, suite))
    total = sum(len(plan.prompts(s.scene)) for s in plan.sequences())
    print(f"bench: replaying the seed's programs, {len(plan.sequences())} sequences, {total} episodes, "
          f"{args.jobs} job(s) -> {out}", file=sys.stderr)
    command, load0, started = _command(), os.getloadavg(), time.strftime("%Y-%m-%d %H:%M:%S %Z")
    commit = _git_head()  # now: the code these episodes run
    stats = _run_guarded(plan, args, total, out, factory=ReplayFactory(str(ref_dir)))
    ids = set(plan.prompt_ids or ()) or None
    episodes = [e for e in EpisodeLog(out / "episodes.jsonl").load() if e.variant in systems
                and e.scene in scenes and (ids is None or e.prompt_id in ids)]
    missing = {k for k in missing_rows(ref_dir, systems, scenes, suite) if ids is None or k[3] in ids}
    cpu = sum(float(e.extra.get("cpu_s", 0.0)) for e in episodes)
    _append_run_record(out, {"command": command, "commit": commit, "started": started, "jobs": args.jobs, **stats,
                             "episodes_cpu_s": round(cpu, 2), "loadavg_start": load0,
                             "loadavg_end": os.getloadavg(), "cpus": os.cpu_count()})
    written = write_results(out, suite, [e for e in episodes if e.key not in missing], command,
                            note="Replay of the seed's released programs (no LLM); see replay.md.")
    written.append(write_replay_report(out, suite, episodes, missing, command, commit))
    ok = sum(e.success for e in episodes if e.key not in missing)
    print(f"bench: replay {stats['recorded']} episodes run, {stats['skipped']} skipped as done, "
          f"{stats['wall_s']:.1f} s wall ({cpu:.1f} s CPU in turns); success {ok}/"
          f"{sum(1 for e in episodes if e.key not in missing)}; wrote {', '.join(str(w) for w in written)}",
          file=sys.stderr)
    return 0


def _git_head() -> str:
    """The commit the code ran at, "+dirty" with uncommitted changes (empty outside a git checkout)."""
    import subprocess

    def git(*a: str) -> str | None:
        try:
            r = subprocess.run(["git", *a], check=False, cwd=Path(__file__).parent, capture_output=True,
                               text=True, timeout=10)
        except (OSError, subprocess.SubprocessError):
            return None
        return r.stdout.strip() if r.returncode == 0 else None

    head = git("rev-parse", "HEAD")
    if not head:
        return ""
    return head + ("+dirty" if git("status", "--porcelain", "--untracked-files=no") else "")


def _backend(args: argparse.Namespace):
    from .backends import BackendConfig, make_backend

    try:
        config = BackendConfig(kind=getattr(args, "backend", "pool"), jobs=args.jobs,
                               ray_address=getattr(args, "ray_address", None))
    except ValueError as e:
        raise ConfigError(str(e)) from None
    if config.kind == "ray":
        try:
            import ray  # noqa: F401 -- fail fast, before any sequence starts
        except ImportError:
            raise ConfigError("--backend ray needs Ray: pip install 'skillcomposer[cluster]'") from None
    return make_backend(config)


def _run_with_progress(plan, args, total: int, factory=None) -> dict:
    from .runner import default_session_factory, run_plan

    factory = factory or default_session_factory
    backend = _backend(args)
    if args.no_progress:
        return run_plan(plan, resume=args.resume, factory=factory, backend=backend)
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (TextColumn("[bold]bench[/bold]"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[ok]}"),
               TimeElapsedColumn(), TimeRemainingColumn(), TextColumn("{task.description}"))
    with Progress(*columns, transient=False) as progress:
        done = len(EpisodeLog(plan.out / "episodes.jsonl").done()) if args.resume else 0
        bar = progress.add_task("", total=total, completed=min(done, total), ok="")
        wins = [0, 0]

        def on_episode(msg: dict) -> None:
            wins[0] += bool(msg.get("success"))
            wins[1] += 1
            progress.update(bar, advance=1, ok=f"{wins[0]}/{wins[1]} ok",
                            description=f"{msg.get('sequence')} p{msg.get('prompt_id')}")

        return run_plan(plan, resume=args.resume, on_episode=on_episode, factory=factory, backend=backend)


def _command() -> str:
    if sys.argv[1:2] == ["bench"]:
        return "skillcomposer " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    return "skillcomposer bench ..."


def _sigterm(signum, frame) -> None:
    raise KeyboardInterrupt


def _append_run_record(out: Path, record: dict) -> None:
    """runs.jsonl: one line per invocation (wall time, load), so a resumed run's timings stay visible."""
    with (out / "runs.jsonl").open("a", encoding="utf-8") as fh:
        fh.write(json.dumps(record) + "\n")
