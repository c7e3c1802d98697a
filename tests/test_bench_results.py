"""The committed benchmark results match the code: every docs/results/<name>/ folder cites (in its README.md,
"from commit `HASH`") a commit at or after the last commit that changed the code they measure -- the simulator,
the planner, the agent loop, the skill learner (the Stitch variants' macros), or the success checks. Regenerate
with `python scripts/regenerate_results.py` (the README's "The benchmark" section)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"
# What a benchmark figure depends on: change any of these and the committed results are stale.
MEASURED = ("src/skillcomposer/sim", "src/skillcomposer/planner", "src/skillcomposer/agent",
            "src/skillcomposer/skills", "src/skillcomposer/bench/checks.py", "src/skillcomposer/bench/objects.py",
            "src/skillcomposer/bench/feeding.py", "src/skillcomposer/bench/tasks.py",
            "src/skillcomposer/bench/data")  # the prompts and the verb readings
CITED = re.compile(r"from commit `([0-9a-f]{7,40})`")


def git(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True, check=False)


@pytest.fixture(scope="module")
def repo():
    if shutil.which("git") is None:
        pytest.skip("git is not installed, so the results' commit cannot be compared with the code's history")
    if git("rev-parse", "--is-inside-work-tree").stdout.strip() != "true":
        pytest.skip("not a git checkout (e.g. an sdist): there is no history to compare the results with")
    if git("rev-parse", "--is-shallow-repository").stdout.strip() == "true":
        pytest.skip("a shallow clone: the commit the results cite may be missing from its history")
    return ROOT


def result_dirs() -> list[Path]:
    return sorted(p for p in RESULTS.iterdir() if p.is_dir()) if RESULTS.is_dir() else []


def cited_commit(folder: Path) -> str:
    readme = folder / "README.md"
    assert readme.exists(), f"{folder.relative_to(ROOT)} has no README.md saying which commit made it"
    m = CITED.search(readme.read_text(encoding="utf-8"))
    assert m, f"{readme.relative_to(ROOT)} does not cite the commit it came from (\"from commit `HASH`\")"
    return m.group(1)


def last_change() -> str:
    out = git("log", "-1", "--format=%H", "--", *MEASURED)
    assert out.returncode == 0 and out.stdout.strip(), out.stderr
    return out.stdout.strip()


@pytest.mark.parametrize("folder", result_dirs(), ids=lambda p: p.name)
def test_results_cite_a_commit_at_or_after_the_last_change_to_what_they_measure(repo, folder):
    cited = cited_commit(folder)
    full = git("rev-parse", "--verify", "--quiet", f"{cited}^{{commit}}")
    assert full.returncode == 0, f"{folder.name}: the cited commit {cited} is not in this repository's history"
    last = last_change()
    fresh = git("merge-base", "--is-ancestor", last, full.stdout.strip()).returncode == 0
    subject = git("log", "-1", "--format=%h %s", last).stdout.strip()
    assert fresh, (f"docs/results/{folder.name}/ comes from {cited}, but the code it measures changed after that "
                   f"(last: {subject}); regenerate it: python scripts/regenerate_results.py")


def test_the_citation_pattern_reads_the_readmes_phrase():
    assert CITED.search("The files here came from commit `eca4b34`, exported").group(1) == "eca4b34"
    assert CITED.search("from commit eca4b34") is None
