"""Regenerate docs/results/offline/ from a clean export of HEAD, so the committed figures come from committed code.

    python scripts/regenerate_results.py [--jobs 2] [--runs 1]      # from the repository's root, then commit

`git archive HEAD` is unpacked into a temporary folder (nobody's uncommitted work is in the run), the offline
benchmark runs there with this Python and the export's source, and table.md, macros.png, episodes.jsonl,
runs.jsonl, compare.md and a README.md citing the commit are written to docs/results/offline/.
tests/test_bench_results.py fails while that commit is older than the last change to the code they measure.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

FILES = ("table.md", "macros.png", "episodes.jsonl", "runs.jsonl")
SYSTEM = {"coder": "Coder", "coder+eval": "Coder + Eval", "coder+stitch": "Coder + Stitch", "full": "SkillComposer"}


def git(root: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, check=True).stdout.strip()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--dest", default="docs/results/offline", help="folder to write, relative to the root")
    ap.add_argument("--prompts", default=None, help="only these prompt ids (a smoke run; not for committing)")
    args = ap.parse_args(argv)
    root = Path(git(Path.cwd(), "rev-parse", "--show-toplevel"))
    commit = git(root, "rev-parse", "--short=7", "HEAD")
    dirty = git(root, "status", "--porcelain", "--", "src")
    if dirty:
        print(f"note: src/ has uncommitted changes; they are NOT in this run (it measures {commit}):\n{dirty}",
              file=sys.stderr)
    dest = root / args.dest
    with tempfile.TemporaryDirectory(prefix="skillcomposer-results-") as tmp:
        export, out = Path(tmp) / "export", Path(tmp) / "out"
        export.mkdir()
        archive = subprocess.run(["git", "-C", str(root), "archive", "HEAD"], capture_output=True, check=True)
        subprocess.run(["tar", "-x", "-C", str(export)], input=archive.stdout, check=True)
        env = {**os.environ, "PYTHONPATH": str(export / "src"), "MUJOCO_GL": "egl", "MALLOC_ARENA_MAX": "2",
               "GRADIO_ANALYTICS_ENABLED": "False"}
        bench = [sys.executable, "-m", "skillcomposer.cli", "bench"]
        subset = ["--prompts", args.prompts] if args.prompts else []
        command = ["--llm", "offline", "--runs", str(args.runs), "--jobs", str(args.jobs), *subset, "--out",
                   str(out), "--no-progress"]
        started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
        subprocess.run([*bench, *command], cwd=export, env=env, check=True)
        dest.mkdir(parents=True, exist_ok=True)
        for name in FILES:
            shutil.copyfile(out / name, dest / name)
        reference = root.parent / "shared" / "reference"
        compare = None
        if reference.is_dir():
            compare = subprocess.run([*bench, "--compare-reference", "--out", str(out), "--reference", str(reference)],
                                     cwd=export, env=env, capture_output=True, text=True, check=True).stdout
            (dest / "compare.md").write_text(compare, encoding="utf-8")
        readme = render_readme(commit, started, " ".join(["skillcomposer bench", *command[:-3], "--out DIR",
                                                          "--no-progress"]), out, compare is not None)
        (dest / "README.md").write_text(readme, encoding="utf-8")
    print(f"wrote {dest} from {commit}; commit it (git add {args.dest})")
    return 0


def render_readme(commit: str, started: str, command: str, out: Path, with_compare: bool) -> str:
    episodes = [json.loads(x) for x in (out / "episodes.jsonl").read_text(encoding="utf-8").splitlines() if x]
    run = json.loads((out / "runs.jsonl").read_text(encoding="utf-8").splitlines()[-1])
    lines = [
        "# Offline benchmark run (the offline planner, every variant and scene)", "",
        (f"The files here came from commit `{commit}`, exported with `git archive` to a clean folder so that no "
        f"one's uncommitted work was in the run, on {started}, by `python scripts/regenerate_results.py` running:"),
        "", "```", command, "```", "",
        (f"Wall time {run.get('wall_s', 0):.0f} s with {run.get('jobs')} job(s) on {run.get('cpus')} CPUs, load "
        f"average {_load(run.get('loadavg_start'))} at the start and {_load(run.get('loadavg_end'))} at the end; "
        f"the turns used {run.get('episodes_cpu_s', 0):.0f} s of CPU (the figure to trust on a shared machine)."),
        "", "Files: `table.md` (the paper's Table 1 layout and per-prompt detail), `episodes.jsonl` (one line per "
        "episode with its check's reason), `runs.jsonl`, `macros.png`"
        + (", `compare.md` (beside the seed's released runs)" if with_compare else "") + ".",
        ("Success is judged only from the world (start, the trajectory recorded while the program ran, end) by each "
        "prompt's check in `src/skillcomposer/bench/objects.py` and `feeding.py` (readings: "
        "`bench/data/readings.yaml`)."), "",
        "## Prompts solved", "",
    ]
    variants = [v for v in SYSTEM if any(e["variant"] == v for e in episodes)]
    lines += ["| Category | " + " | ".join(SYSTEM[v] for v in variants) + " |",
              "|---|" + "---|" * len(variants)]
    per: dict[tuple[str, str], list[bool]] = defaultdict(list)
    order: list[str] = []
    for e in sorted(episodes, key=lambda e: e["prompt_id"]):
        per[(e["category"], e["variant"])].append(bool(e["success"]))
        if e["category"] not in order:
            order.append(e["category"])
    for cat in [*order, None]:
        cells = []
        for v in variants:
            oks = [ok for (c, vv), xs in per.items() if vv == v and (cat is None or c == cat) for ok in xs]
            cells.append(f"{sum(oks)}/{len(oks)}")
        lines.append(f"| {cat or '**All**'} | " + " | ".join(cells) + " |")
    main_variant = "full" if "full" in variants else variants[-1]
    failed = sorted((e for e in episodes if e["variant"] == main_variant and not e["success"]),
                    key=lambda e: (e["prompt_id"], e["run"]))
    lines += ["", f"## Not solved by {SYSTEM[main_variant]}", ""]
    lines += [f"- {e['prompt_id']} ({e['prompt']}): {_why(e)}" for e in failed]
    return "\n".join(lines) + "\n"


def _why(e: dict) -> str:
    if not e.get("accepted"):
        return "no program was accepted, nothing ran: " + _short(e.get("error") or "")
    return _short(e.get("reason") or "")


def _load(v) -> str:
    return "/".join(f"{x:.1f}" for x in v) if isinstance(v, list) else "?"


def _short(text: str, n: int = 220) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 1] + "…"


if __name__ == "__main__":
    sys.exit(main())
