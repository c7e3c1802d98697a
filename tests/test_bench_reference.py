"""The seed's released runs, read in Table 1's layout: the paper's cells come back exactly."""

from __future__ import annotations

from pathlib import Path

import pytest

from skillcomposer.bench.metrics import summarize
from skillcomposer.bench.reference import load_reference
from skillcomposer.bench.report import compare_table
from skillcomposer.bench.suite import load_suite

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"
SUITE = load_suite()


@pytest.fixture(scope="module")
def ref():
    if not (REFERENCE / "runs").is_dir():
        pytest.skip(f"the seed's reference data is not at {REFERENCE} (only in the development workspace)")
    return load_reference(REFERENCE, SUITE)


def test_every_row_matches_a_suite_prompt_and_five_runs_per_folder(ref):
    assert ref.unmatched_prompts == []
    assert all(len(files) == 5 for files in ref.files.values()) and len(ref.files) == 8
    assert ref.files["all_objects"][0].startswith("eval_20260715")


@pytest.mark.parametrize("system,category,metric,cell", [
    ("coder", "Object Manipulation", "program_length", "1.00 ± 0.00"),
    ("coder+eval", "Goal Planning", "program_length", "13.07 ± 11.21"),
    ("coder+stitch", "Goal Planning", "program_length", "0.64 ± 0.22"),
    ("full", "Multi-Step Human-Robot Interaction", "program_length", "5.50 ± 1.75"),
    ("full", "Object Manipulation", "macro_usage", "8.00 ± 17.89"),
    ("full", "Goal Planning", "macro_usage", "86.00 ± 21.91"),
    ("coder+stitch", "Multi-Step Human-Robot Interaction", "macro_usage", "5.00 ± 10.54"),
    ("full", "Human-Robot Interaction", "runtime", "33.36 ± 12.14"),
    ("coder+eval", "Human-Robot Interaction", "runtime", "47.49 ± 15.50"),
])
def test_paper_table_1_cells_are_reproduced(ref, system, category, metric, cell):
    assert summarize(ref.obs(metric))[(system, category)].fmt() == cell


def test_parsed_code_agrees_with_the_seeds_length_column_but_for_one_row(ref):
    bad = ref.length_mismatches()
    assert len(bad) <= 1, bad


def test_compare_table_without_our_runs_has_the_seed_columns(ref):
    md = compare_table(SUITE, ref, None)
    assert "Program Length (seed)" in md and "(ours)" not in md
    assert md.count("\n") == 2 + 6 * 4
