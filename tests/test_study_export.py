"""The export on synthetic records: per-participant rows, the Table 2 summary, SUS means, the paired t-test and
Cohen's d checked by hand, the plot, and the CLI's messages for a wrong folder."""

from __future__ import annotations

import csv
import math

import pytest
from test_study_store import FakeClock
from test_study_study import GOOD

from skillcomposer.cli import main
from skillcomposer.study.export import export, paired
from skillcomposer.study.store import StudyStore
from skillcomposer.study.study import parse_study

# (participant, condition, prompts, seconds from first prompt, success), SUS answers per (participant, condition)
TASKS = [("P1", "A", 3, 60.0, 0), ("P1", "B", 1, 20.0, 1), ("P2", "A", 2, 40.0, 1), ("P2", "B", 1, 10.0, 1),
         ("P3", "A", 4, 90.0, 0), ("P3", "B", 2, 30.0, 1)]
SUS = {("P1", "A"): [3] * 10, ("P1", "B"): [4, 2, 5, 1, 4, 2, 5, 2, 4, 1],  # 50, 85
       ("P2", "A"): [4, 2] * 5, ("P2", "B"): [5, 1] * 5,  # 75, 100
       ("P3", "A"): [2, 4] * 5, ("P3", "B"): [4, 2] * 5}  # 25, 75


def write_records(path):
    clock = FakeClock()
    st = StudyStore(path / "study.db", clock=clock)
    for p, c, n, secs, ok in TASKS:
        st.join(p, "t", ["A", "B"])
        pr = st.open_task(p, c, 1, "practice", True, "bananas", None)
        st.close_task(pr, "done", None, None, True)
        row = st.open_task(p, c, 1 if c == "A" else 2, "peach", False, "feeding", 24)
        clock.now += 5
        start = clock.now
        for i in range(n):
            st.add_prompt(row, f"prompt {i}", None, None, True, True, None, None)
            clock.now = start if i == 0 else clock.now + 1
        clock.now = start + secs
        st.close_task(row, "done" if ok else "gave_up", bool(ok), "why", bool(ok))
    for (p, c), ans in SUS.items():
        st.save_answers(p, c, {**{f"sus{i + 1}": a for i, a in enumerate(ans)}, "easy": 4 if c == "A" else 6})
    st.close()


@pytest.fixture
def exported(tmp_path):
    write_records(tmp_path / "data")
    study = parse_study(GOOD)
    files = export(study, tmp_path / "data", tmp_path / "out")
    return tmp_path / "out", files


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_participant_csv(exported):
    out, _ = exported
    rows = read_csv(out / "participants" / "P1.csv")
    assert [(r["condition"], r["task"], r["n_prompts"], r["time_s"], r["success"], r["sus"]) for r in rows] == [
        ("A", "peach", "3", "60.0", "0", "50.0"), ("B", "peach", "1", "20.0", "1", "85.0")]  # practice left out
    assert rows[0]["prompts"] == '["prompt 0", "prompt 1", "prompt 2"]' and rows[0]["ending"] == "gave_up"


def test_summary_table(exported):
    out, _ = exported
    rows = {r["task"]: r for r in read_csv(out / "summary.csv")}
    peach = rows["peach"]
    assert peach["A success"] == "33% (3)" and peach["B success"] == "100% (3)"
    assert peach["A prompts"] == "3.0 ± 1.0" and peach["B time (s)"] == "20.0 ± 10.0"
    assert "| peach |" in (out / "summary.md").read_text()
    q = {r["condition"]: r for r in read_csv(out / "questionnaire.csv")}
    assert q["A"]["sus"] == "50.0 ± 25.0" and q["B"]["sus"] == "86.7 ± 12.6"


def test_paired_stats_by_hand(exported):
    out, _ = exported
    st = {r["measure"]: r for r in read_csv(out / "stats.csv")}
    # SUS differences B - A: 35, 25, 50 -> mean 36.667, sd 12.583; d = 2.914; t = d * sqrt(3) = 5.047
    sus = st["sus"]
    assert (sus["condition_a"], sus["condition_b"], sus["n"]) == ("A", "B", "3")
    assert float(sus["cohens_d"]) == pytest.approx(36.6667 / 12.5831, abs=1e-3)
    assert float(sus["t"]) == pytest.approx(36.6667 / 12.5831 * math.sqrt(3), abs=1e-3)
    assert 0.01 < float(sus["p"]) < 0.05
    assert st["easy"]["t"] == ""  # every difference is 2: no variance, no test
    assert float(st["time_s"]["mean_a"]) == pytest.approx(63.333, abs=1e-3)


def test_plot_is_written(exported):
    out, files = exported
    png = out / "questionnaire.png"
    assert png in files and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_paired_needs_two():
    assert paired([1.0], [2.0])["t"] is None


def test_cli_export(tmp_path, capsys):
    write_records(tmp_path / "data")
    spec = tmp_path / "s.yaml"
    spec.write_text(GOOD)
    assert main(["study", "export", "--study", str(spec), "--data", str(tmp_path / "data"),
                 "--out", str(tmp_path / "o")]) == 0
    assert "summary.csv" in capsys.readouterr().out
    assert main(["study", "export", "--study", str(spec), "--data", str(tmp_path / "nowhere"),
                 "--out", str(tmp_path / "o")]) == 2
    assert "no study.db here" in capsys.readouterr().err
    assert main(["study", "export", "--study", str(tmp_path / "none.yaml"), "--data", str(tmp_path / "data"),
                 "--out", str(tmp_path / "o")]) == 2
    assert "no such study file" in capsys.readouterr().err
