"""Table 1 statistics, layout, the per-prompt tables and the macro figure, on synthetic episodes."""

from __future__ import annotations

import pytest

from skillcomposer.bench.episodes import Episode
from skillcomposer.bench.metrics import Obs, summarize
from skillcomposer.bench.report import main_table, write_results
from skillcomposer.bench.suite import load_suite

SUITE = load_suite()


def ep(variant, pid, run, success, length=2, macros=0, runtime=1.0, after=0):
    p = SUITE.by_id(pid)
    return Episode(variant=variant, scene=p.env, run=run, prompt_id=pid, prompt=p.text, category=p.category,
                   success=success, reason="r", accepted=success, attempts=1, program_length=length,
                   macro_calls=macros, runtime_s=runtime, llm_s=0.25 * runtime, macros_after=after, llm="fake")


def test_category_stat_is_mean_and_sample_sd_over_per_prompt_means():
    # The paper's 8.00 ± 17.89: one prompt of five at 40 %, the rest at 0.
    obs = [Obs("full", "OM", pid, 40.0 if pid == 5 else 0.0) for pid in range(1, 6)]
    st = summarize(obs)[("full", "OM")]
    assert st.fmt() == "8.00 ± 17.89" and st.n == 5
    # Runs are averaged per prompt first; None values (empty programs) are left out of the mean.
    obs = [Obs("v", "C", 1, 1.0), Obs("v", "C", 1, 0.0), Obs("v", "C", 2, None), Obs("v", "C", 2, 1.0)]
    st = summarize(obs)[("v", "C")]
    assert st.mean == pytest.approx(0.75) and st.sd == pytest.approx(0.353553, abs=1e-5)


def synthetic():
    eps = []
    for run in (1, 2):
        for pid in range(1, 6):
            eps.append(ep("coder", pid, run, success=pid <= 4, runtime=1.0))
            eps.append(ep("full", pid, run, success=True, macros=1 if pid == 5 else 0, runtime=3.0, after=pid))
        eps.append(ep("full", 21, run, success=run == 1, length=4, macros=2, runtime=2.0, after=1))
    return eps


def test_main_table_has_the_seed_layout_and_marks_the_best():
    md = main_table(SUITE, synthetic())
    lines = md.splitlines()
    assert lines[0] == ("| Prompt Category | Example Prompt | System | Success Rate | Program Length | "
                        "Macro Usage (%) | Runtime (s) |")
    om = next(ln for ln in lines if "Object Manipulation" in ln)
    assert "*Grab a yellow fruit*" in om and "| Coder | 0.80 ± 0.45 |" in om
    full = lines[lines.index(om) + 1]
    assert "| SkillComposer | **1.00 ± 0.00** |" in full and "10.00 ± 22.36" in full
    assert "| -- |" in om  # no macro usage for a system without learning
    assert "**1.000 ± 0.000**" in om  # the fastest
    hri = lines.index(next(ln for ln in lines if ln.startswith("| Human-Robot Interaction")))
    assert "| Coder | n/a |" in lines[hri]  # no coder episodes in Feeding
    assert "| SkillComposer | 0.50 ± 0.00 | 4.00 ± 0.00 | 50.00 ± 0.00 |" in lines[hri + 1]  # alone: no bold


def test_write_results_writes_table_and_figure(tmp_path):
    paths = write_results(tmp_path, SUITE, synthetic(), "skillcomposer bench --out X")
    table = (tmp_path / "table.md").read_text()
    assert "`skillcomposer bench --out X`" in table and "Coder: fake; runs: 2; episodes: 22" in table
    assert "| 5 | Grab the cylindrical object | 0.00 | 1.00 |" in table
    assert "Coder, 5 *Grab the cylindrical object*" in table  # the failure list names it
    png = tmp_path / "macros.png"
    assert png in paths and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
