"""`skillcomposer study export`: the study's records as files for analysis.

- participants/<id>.csv: one row per task (practice excluded), with that condition's questionnaire answers;
- prompts.csv: every prompt with its program and outcome;
- summary.csv / summary.md: the seed's Table 2 layout, success rate, number of prompts and task time
  (mean ± sd) per condition × task, plus an "all tasks" row;
- questionnaire.csv: SUS and Likert means ± sd per condition; questionnaire.png: those means with sd bars;
- stats.csv: per pair of conditions, a paired t-test and Cohen's d (d_z: mean difference / sd of differences)
  over participants who did both, for SUS, each Likert item, success rate, prompts and time per task.
Task time runs from the first prompt to Done / Give up; a task closed without any prompt has no time.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from statistics import mean, stdev
from typing import Any

from .store import StudyStore
from .study import Study, StudyError, sus_score

TASK_FIELDS = ("participant", "position", "condition", "task", "scene", "ending", "success", "check_id",
               "check_ok", "check_reason", "n_prompts", "time_s", "prompts")


@dataclass
class Data:
    tasks: list[dict[str, Any]]  # finished, non-practice task rows with time_s and prompts
    answers: dict[tuple[str, str], dict[str, int]]  # (participant, condition) -> item -> value
    prompts: list[dict[str, Any]]


def read(study: Study, data_dir: str | Path) -> Data:
    db = Path(data_dir) / "study.db"
    if not db.is_file():
        raise StudyError(f"{data_dir}: no study.db here; pass the --study-out folder the study page wrote to")
    store = StudyStore(db)
    try:
        tasks, prompts = [], []
        for t in store.tasks():
            ps = store.prompts(t["id"])
            for p in ps:
                prompts.append({"participant": t["participant"], "condition": t["condition"], "task": t["task"],
                                "practice": t["practice"], **{k: p[k] for k in (
                                    "idx", "at", "prompt", "program", "expanded", "accepted", "executed", "error",
                                    "summary")}})
            if t["practice"] or t["ended"] is None:
                continue
            t = dict(t)
            t["time_s"] = round(t["ended"] - t["started"], 3) if t["started"] is not None else None
            t["prompts"] = json.dumps([p["prompt"] for p in ps])
            tasks.append(t)
        answers: dict[tuple[str, str], dict[str, int]] = {}
        for a in store.answers():
            answers.setdefault((a["participant"], a["condition"]), {})[a["item"]] = int(a["value"])
    finally:
        store.close()
    return Data(tasks, answers, prompts)


def questionnaire_scores(study: Study, answers: dict[str, int]) -> dict[str, float]:
    """SUS (0-100, when all ten answers are there) and each Likert item, for one participant × condition."""
    out: dict[str, float] = {}
    if study.sus and all(f"sus{i}" in answers for i in range(1, 11)):
        out["sus"] = sus_score([answers[f"sus{i}"] for i in range(1, 11)])
    for item in study.likert:
        if item.id in answers:
            out[item.id] = float(answers[item.id])
    return out


def measures(study: Study) -> list[str]:
    return (["sus"] if study.sus else []) + [i.id for i in study.likert]


def fmt(values: list[float], digits: int = 1) -> str:
    vals = [v for v in values if v is not None]
    if not vals:
        return "–"
    if len(vals) == 1:
        return f"{vals[0]:.{digits}f}"
    return f"{mean(vals):.{digits}f} ± {stdev(vals):.{digits}f}"


def summary_rows(study: Study, data: Data) -> list[dict[str, str]]:
    rows = []
    groups = [(t.id, [t.id]) for t in study.tasks] + [("all tasks", [t.id for t in study.tasks])]
    for label, ids in groups:
        row = {"task": label}
        for c in study.conditions:
            ts = [t for t in data.tasks if t["condition"] == c.name and t["task"] in ids]
            rate = f"{100 * sum(t['success'] for t in ts) / len(ts):.0f}% ({len(ts)})" if ts else "–"
            row[f"{c.name} success"] = rate
            row[f"{c.name} prompts"] = fmt([float(t["n_prompts"]) for t in ts])
            row[f"{c.name} time (s)"] = fmt([t["time_s"] for t in ts])
        rows.append(row)
    return rows


def per_participant(study: Study, data: Data, measure: str) -> dict[str, dict[str, float]]:
    """participant -> condition -> value: a questionnaire score, or a task measure averaged over the tasks."""
    out: dict[str, dict[str, float]] = {}
    if measure in ("success", "n_prompts", "time_s"):
        acc: dict[tuple[str, str], list[float]] = {}
        for t in data.tasks:
            v = t[measure]
            if v is not None:
                acc.setdefault((t["participant"], t["condition"]), []).append(float(v))
        for (p, c), vs in acc.items():
            out.setdefault(p, {})[c] = mean(vs)
        return out
    for (p, c), ans in data.answers.items():
        s = questionnaire_scores(study, ans)
        if measure in s:
            out.setdefault(p, {})[c] = s[measure]
    return out


def paired(a: list[float], b: list[float]) -> dict[str, float | None]:
    """Paired t-test (scipy) and Cohen's d_z of b - a; None where n < 2 or the differences do not vary."""
    from scipy import stats

    diffs = [y - x for x, y in zip(a, b)]
    res: dict[str, float | None] = {"n": len(diffs), "t": None, "p": None, "d": None}
    if len(diffs) >= 2 and stdev(diffs) > 0:
        t = stats.ttest_rel(b, a)
        res.update(t=float(t.statistic), p=float(t.pvalue), d=mean(diffs) / stdev(diffs))
    return res


def stats_rows(study: Study, data: Data) -> list[dict[str, Any]]:
    rows = []
    for ca, cb in itertools.combinations([c.name for c in study.conditions], 2):
        for m in [*measures(study), "success", "n_prompts", "time_s"]:
            pp = per_participant(study, data, m)
            both = sorted(p for p, v in pp.items() if ca in v and cb in v)
            a, b = [pp[p][ca] for p in both], [pp[p][cb] for p in both]
            r = paired(a, b)
            rows.append({"measure": m, "condition_a": ca, "condition_b": cb, "n": r["n"],
                         "mean_a": _num(mean(a) if a else None), "mean_b": _num(mean(b) if b else None),
                         "t": _num(r["t"]), "p": _num(r["p"], 4), "cohens_d": _num(r["d"])})
    return rows


def _num(v: float | None, digits: int = 3) -> str:
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def export(study: Study, data_dir: str | Path, out_dir: str | Path) -> list[Path]:
    data = read(study, data_dir)
    out = Path(out_dir)
    (out / "participants").mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    qcols = measures(study)
    for pid in sorted({t["participant"] for t in data.tasks} | {p for p, _ in data.answers}):
        rows = []
        for t in (t for t in data.tasks if t["participant"] == pid):
            row = {k: t[k] for k in TASK_FIELDS}
            row.update(questionnaire_scores(study, data.answers.get((pid, t["condition"]), {})))
            rows.append(row)
        written.append(_csv(out / "participants" / f"{pid}.csv", rows, [*TASK_FIELDS, *qcols]))
    written.append(_csv(out / "prompts.csv", data.prompts, ["participant", "condition", "task", "practice", "idx",
                                                            "at", "prompt", "program", "expanded", "accepted",
                                                            "executed", "error", "summary"]))
    summary = summary_rows(study, data)
    cols = list(summary[0])
    written.append(_csv(out / "summary.csv", summary, cols))
    md = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    md += ["| " + " | ".join(r[c] for c in cols) + " |" for r in summary]
    q = questionnaire_rows(study, data)
    qcols_md = list(q[0]) if q else []
    if q:
        md += ["", "| " + " | ".join(qcols_md) + " |", "|" + "---|" * len(qcols_md)]
        md += ["| " + " | ".join(r[c] for c in qcols_md) + " |" for r in q]
    (out / "summary.md").write_text("\n".join(md) + "\n", encoding="utf-8")
    written.append(out / "summary.md")
    written.append(_csv(out / "questionnaire.csv", q, qcols_md or ["condition"]))
    st = stats_rows(study, data)
    written.append(_csv(out / "stats.csv", st, ["measure", "condition_a", "condition_b", "n", "mean_a", "mean_b",
                                                "t", "p", "cohens_d"]))
    written.append(plot(study, data, out / "questionnaire.png"))
    return written


def questionnaire_rows(study: Study, data: Data) -> list[dict[str, str]]:
    rows = []
    for c in study.conditions:
        row = {"condition": c.name}
        for m in measures(study):
            vals = [s[m] for (p, cond), ans in data.answers.items() if cond == c.name
                    for s in [questionnaire_scores(study, ans)] if m in s]
            row[m] = fmt(vals)
        rows.append(row)
    return rows


def plot(study: Study, data: Data, path: Path) -> Path:
    """Means with sd error bars per condition: SUS (0-100) on the left, the 7-point items on the right."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = ([("SUS score", ["sus"], (0, 100))] if study.sus else []) + (
        [("Likert (1-7)", [i.id for i in study.likert], (1, 7))] if study.likert else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(4 + 2.2 * sum(len(p[1]) for p in panels), 3.6),
                             squeeze=False, gridspec_kw={"width_ratios": [max(1, len(p[1])) for p in panels]})
    width = 0.8 / len(study.conditions)
    for ax, (title, items, lim) in zip(axes[0], panels):
        for k, c in enumerate(study.conditions):
            means, sds = [], []
            for m in items:
                vals = [s[m] for (p, cond), ans in data.answers.items() if cond == c.name
                        for s in [questionnaire_scores(study, ans)] if m in s]
                means.append(mean(vals) if vals else 0.0)
                sds.append(stdev(vals) if len(vals) > 1 else 0.0)
            xs = [i + (k - (len(study.conditions) - 1) / 2) * width for i in range(len(items))]
            ax.bar(xs, means, width, yerr=sds, capsize=3, label=c.name)
        ax.set_xticks(range(len(items)), items, rotation=20)
        ax.set_ylim(*lim)
        ax.set_title(title)
        ax.set_ylabel("mean ± sd")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _csv(path: Path, rows: list[dict[str, Any]], fields: list[str]) -> Path:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})
    return path
