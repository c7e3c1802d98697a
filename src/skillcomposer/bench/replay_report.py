"""The replay's results: success per category beside the paper's Table 1, each failing seed program with its
cause, and the failures counted by cause (for the people fixing the robot's body)."""

from __future__ import annotations

import json
import re
import statistics
from collections import Counter, defaultdict
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from .episodes import Episode
from .metrics import VARIANT_LABELS, Obs, summarize
from .suite import Suite

# Failure causes, in the order the report lists them. The first seven are the body's and the seed's; the last
# ones are what is left.
CAUSES = ("slip", "one-finger", "refused placement", "reach", "hand-over", "grasp missed", "release misplaced",
          "safety refused", "check", "seed program wrong", "other")
_VERDICTS = {"seed": ("seed program wrong", "(reviewed)"), "check": ("check", "(check questioned)"),
             "body": ("release misplaced", "(reviewed: the program is right)")}
_STOPS = ("refused placement", "reach")  # stops a review may explain (the program asked for the impossible)
TARGETS = {"coder": 0.15, "coder+eval": 0.10}  # issue 13's "done when": within this of the paper per category


HANDED = "released in front of the person, and the check says: "


def _data(name: str) -> dict[str, Any]:
    return yaml.safe_load(resources.files("skillcomposer.bench").joinpath(f"data/{name}").read_text("utf-8"))


@lru_cache(maxsize=1)
def paper_table() -> dict[str, Any]:
    return _data("paper_table1.yaml")


@lru_cache(maxsize=1)
def review() -> dict[str, Any]:
    return _data("replay_review.yaml")


def reviewed(system: str, prompt_id: int, run: int) -> dict[str, Any] | None:
    """The hand review of one seed program that ran to its end (a hand-over attempt included) and failed its
    check (None if not reviewed)."""
    for entry in (review().get(system) or {}).get(prompt_id) or []:
        if entry["runs"] == "all" or run in entry["runs"]:
            return entry
    return None


# ------------------------------------------------------------------------------------------ failure causes


def failure_cause(ep: Episode, trace: dict[str, Any] | None) -> tuple[str, str]:
    """(cause, detail) of a failed replay episode, read from its trace: where the program stopped and why;
    a program that ran to its end is "check", or what its hand review says. The seed's own wording of the
    prompt is added where it differs from ours (its earlier runs asked for an apple and an orange)."""
    cause, detail = _cause(ep, trace)
    # A program released at the mouth ran to its end too (unlike one stopped on the person), so its review
    # says whether it was the wrong program. One the body stopped (a placement refused, a point out of reach)
    # takes a review marked `stopped`: the program was looked at and the stop is not the body's fault.
    ran = cause == "check" or (cause == "hand-over" and detail.startswith(HANDED))
    stopped = cause in _STOPS
    r = reviewed(ep.variant, ep.prompt_id, ep.run) if ran or stopped else None
    if r is not None and (ran or r.get("stopped")):
        said = "the check says" if ran else f"it stopped ({cause})"
        cause, tag = _VERDICTS[r["verdict"]]
        detail = f"{tag} {r['why']}; {said}: {detail}"
    asked = _seed_prompt(trace)
    if asked and _plain(asked) != _plain(ep.prompt):
        detail = f'{detail} [the seed\'s run asked: "{asked}"]'
    return cause, detail


def _plain(text: str) -> str:
    return " ".join(text.replace("\u2019", "'").split()).lower()


def _seed_prompt(trace: dict[str, Any] | None) -> str | None:
    for a in (trace or {}).get("attempts") or []:
        for m in a.get("messages") or []:
            if isinstance(m, dict) and m.get("seed_prompt"):
                return str(m["seed_prompt"])
    return None


def _cause(ep: Episode, trace: dict[str, Any] | None) -> tuple[str, str]:
    attempts = (trace or {}).get("attempts") or []
    a = attempts[-1] if attempts else {}
    if a.get("parse_error") is not None or (a and not a.get("program") and not a.get("refusal")):
        return "seed program wrong", f"the seed's cell holds no program ({a.get('parse_error') or 'empty'})"
    if a.get("problems"):
        text = "; ".join(a["problems"])
        if "outside the workspace" in text:
            return "reach", f"validator: {text}"
        if "no object named" in text or "not an object that can be picked up" in text:
            return "seed program wrong", f"validator: {text}"
        return "other", f"validator: {text}"
    dry = a.get("dry_run") or {}
    if dry and not dry.get("ok", True):
        return _run_cause(dry.get("kind"), dry.get("reason") or "", f"dry run, {dry.get('function')}")
    if not ep.accepted:
        return _run_cause(None, ep.error or "", "real run")
    if _released_at_mouth((trace or {}).get("turn", {}).get("expanded") or []):
        return "hand-over", f"{HANDED}{ep.reason}"
    return "check", ep.reason


def _run_cause(kind: str | None, reason: str, where: str) -> tuple[str, str]:
    detail = f"{where}: {reason}"
    low = reason.lower()
    if "safety check refused" in low:  # the loop's safety stage, before anything moved
        return "safety refused", detail
    if "slipped" in low:
        return "slip", detail
    if "one finger" in low or "did not close on" in low:
        return "one-finger", detail
    if "too low" in low or "into the table" in low:
        return "refused placement", detail
    if kind == "collision_person" or "person" in low:
        return "hand-over", detail
    if kind == "unreachable" or "out of reach" in low or "unreachable" in low:
        return "reach", detail
    if kind == "unknown_object" or "there is no object" in low:
        return "seed program wrong", detail
    if kind == "grasp_missed" or "closed on nothing" in low or "missed" in low:
        return "grasp missed", detail
    if kind == "already_holding" or "already holds" in low:
        return "seed program wrong", detail + " (the program grasps again with the hand full)"
    if kind == "nothing_held" or "not holding anything" in low:
        return "seed program wrong", detail + " (the program releases with nothing in the hand)"
    return "other", detail


def _released_at_mouth(expanded: list[dict[str, Any]]) -> bool:
    """A release right after a move to the mouth (the last moves before it), i.e. a hand-over attempt."""
    last_target = None
    for c in expanded:
        fn, args = c.get("function"), c.get("args") or {}
        if fn == "move_to_object":
            last_target = args.get("name")
        elif fn == "move_to_position" and not args.get("relative"):
            last_target = None
        elif fn == "release_object" and last_target == "mouth":
            return True
    return False


# ------------------------------------------------------------------------------------------ the report


def load_trace(out: Path, ep: Episode) -> dict[str, Any] | None:
    try:
        return json.loads((out / ep.trace).read_text(encoding="utf-8")) if ep.trace else None
    except (OSError, ValueError):
        return None


def comparison_table(suite: Suite, episodes: list[Episode], systems: list[str], scenes: list[str]) -> str:
    ours = summarize(Obs(e.variant, e.category, e.prompt_id, 1.0 if e.success else 0.0) for e in episodes)
    paper = paper_table()["success"]
    head = "| Prompt Category | System | Paper (Table 1) | Replay here | Replay − paper | Within target |"
    lines = [head, "|---|---|:---:|:---:|:---:|:---:|"]
    for cat in (c for c in suite.categories if c.env in scenes):
        for i, system in enumerate(systems):
            pm, psd = paper.get(cat.name, {}).get(system, [None, None])
            st = ours.get((system, cat.name))
            cell = f"{st.mean:.2f} ± {st.sd:.2f}" if st else "n/a"
            diff = f"{st.mean - pm:+.2f}" if st and pm is not None else "n/a"
            ok = ("yes" if abs(st.mean - pm) <= TARGETS.get(system, 0.1) + 1e-9 else "no") if st and pm is not None \
                else "n/a"
            lines.append(f"| {cat.name if i == 0 else ''} | {VARIANT_LABELS.get(system, system)} | "
                         f"{pm:.2f} ± {psd:.2f} | {cell} | {diff} | {ok} (±{TARGETS.get(system, 0.1):.2f}) |")
    return "\n".join(lines) + "\n"


def per_prompt_list(suite: Suite, episodes: list[Episode], causes: dict, missing: set, systems: list[str]) -> str:
    by = defaultdict(list)
    for e in episodes:
        by[(e.variant, e.prompt_id)].append(e)
    lines = []
    for system in systems:
        lines.append(f"### {VARIANT_LABELS.get(system, system)}\n")
        for p in suite.prompts:
            eps = sorted(by.get((system, p.id), []), key=lambda e: e.run)
            gone = sorted(k[2] for k in missing if k[0] == system and k[3] == p.id)
            if not eps and not gone:
                continue
            ok = sum(e.success for e in eps)
            lines.append(f"- **{p.id}** *{p.text}*: {ok}/{len(eps)} runs succeed"
                         + (f" (no seed row in run {', '.join(map(str, gone))})" if gone else ""))
            for e in eps:
                if not e.success:
                    cause, detail = causes[e.key]
                    lines.append(f"  - run {e.run} ({e.llm.removeprefix('seed-replay:')}): **{cause}**: "
                                 f"{_clip(detail)}")
        lines.append("")
    return "\n".join(lines) + "\n"


def cause_table(episodes: list[Episode], causes: dict, systems: list[str]) -> str:
    counts = {s: Counter(causes[e.key][0] for e in episodes if e.variant == s and not e.success) for s in systems}
    totals = {s: sum(1 for e in episodes if e.variant == s) for s in systems}
    head = "| Cause | " + " | ".join(f"{VARIANT_LABELS.get(s, s)} (of {totals[s]})" for s in systems) + " |"
    lines = [head, "|---|" + "|".join([":---:"] * len(systems)) + "|"]
    for c in CAUSES:
        if any(counts[s][c] for s in systems):
            lines.append(f"| {c} | " + " | ".join(str(counts[s][c]) for s in systems) + " |")
    lines.append("| **succeeded** | " + " | ".join(
        str(sum(1 for e in episodes if e.variant == s and e.success)) for s in systems) + " |")
    return "\n".join(lines) + "\n"


def write_replay_report(out: Path, suite: Suite, episodes: list[Episode], missing: set, command: str,
                        commit: str = "") -> Path:
    """replay.md in `out`. Episodes whose seed row is missing are left out of every figure and listed."""
    kept = [e for e in episodes if e.key not in missing]
    systems = [s for s in ("coder", "coder+eval") if any(e.variant == s for e in kept)]
    scenes = [s for s in ("objects", "feeding") if any(e.scene == s for e in kept)]
    causes = {e.key: failure_cause(e, load_trace(out, e)) for e in kept if not e.success}
    runs = sorted({e.run for e in kept})
    rate = statistics.fmean(1.0 if e.success else 0.0 for e in kept) if kept else 0.0
    ran_at = _episode_commits(out)
    parts = [
        "# The seed's released programs, replayed here\n",
        f"Command: `{command}`" + (f"; this report written at commit `{commit}`" if commit else "")
        + (f"; its episodes ran at {', '.join(f'`{c}`' for c in ran_at)}" if ran_at else "") + "\n",
        (f"{len(kept)} episodes ({len(runs)} runs × prompts with a seed row; {len(missing)} seed rows missing, "
         f"left out); {sum(e.success for e in kept)} succeed ({rate:.2f}). Coder: a script replaying the seed's "
         "GPT programs (no LLM), mapped into our frame by bench/frame_map.py; one attempt, validator, dry run, "
         "real run, scored by the prompt's check (bench/objects.py, bench/feeding.py). Each cell: the mean ± "
         "sample sd over the category's prompts of each prompt's mean over runs, as Table 1.\n"),
        "## Success rate beside the paper's Table 1\n",
        comparison_table(suite, kept, systems, scenes),
        "## Failures by cause\n",
        ("Read from each failed episode's trace: the step that failed in the validator, the dry run or the real "
         "run, and why; *hand-over*: released at the mouth and the check still fails; *check*: the program ran "
         "to its end and the check says the prompt is not done. Such programs were reviewed by hand "
         "(bench/data/replay_review.yaml): *seed program wrong* where the program does not do what its prompt "
         "asks (or names objects the scene lacks, or holds no program), *release misplaced* where the program "
         "is right but a released object did not stay where it was set (slid or fell off), *check (check "
         "questioned)* where the check or our scene is in doubt.\n"),
        cause_table(kept, causes, systems),
        "## Per prompt\n",
        per_prompt_list(suite, kept, causes, missing, systems),
    ]
    out.mkdir(parents=True, exist_ok=True)
    path = out / "replay.md"
    path.write_text("\n".join(parts), encoding="utf-8")
    return path


def _episode_commits(out: Path) -> list[str]:
    """The commits recorded by the invocations that ran episodes into `out` (runs.jsonl)."""
    found: list[str] = []
    try:
        lines = (out / "runs.jsonl").read_text(encoding="utf-8").splitlines()
    except OSError:
        return found
    for line in lines:
        try:
            rec = json.loads(line)
        except ValueError:
            continue
        c = rec.get("commit") if isinstance(rec, dict) and rec.get("recorded") else None
        if c and c not in found:
            found.append(c)
    return found


def _clip(text: str, limit: int = 300) -> str:
    text = re.sub(r"\s+", " ", text)
    return text if len(text) <= limit else text[:limit].rstrip() + " …"
