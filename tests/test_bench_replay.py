"""The replay of the seed's released programs: the frame mapping, reading the seed's CSV cells, failure causes,
and replays through the real session (validator, dry run, real MuJoCo run, the prompt's check)."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import replace
from pathlib import Path

import pytest

from skillcomposer.bench.episodes import EpisodeLog
from skillcomposer.bench.frame_map import FrameMap, SceneFrame, SeedFrame, stated_distances
from skillcomposer.bench.replay import (
    MISSING_ROW,
    ReplayFactory,
    SeedReplayCoder,
    frame_map,
    missing_rows,
    read_seed_rows,
    replay_plan,
    scene_frame,
)
from skillcomposer.bench.replay_report import failure_cause, write_replay_report
from skillcomposer.bench.runner import run_plan
from skillcomposer.bench.suite import load_suite
from skillcomposer.program.model import Call

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"
SEED_DEFAULTS = {  # the seed's primitive defaults, as its schema file states them (written out for the tests)
    "move_to_object": {"offset_x": 0.0, "offset_y": 0.1, "offset_z": 0.0, "duration": 2.0},
    "grasp_object": {"lift_height": 0.5},
    "release_object": {"lift_before_release": True, "lift_height": 0.1},
    "move_to_position": {"duration": 2.0, "relative": False},
}
MOUTH = (-1.02, 1.60, -0.07)


def _fmap(scale=0.6, origin=(-1.19, -0.43), th=0.75, person=False) -> FrameMap:
    seed = SeedFrame(table_top_y=1.235, mouth=MOUTH, mouth_radius=0.05, defaults=SEED_DEFAULTS)
    return FrameMap(seed, SceneFrame("t", scale, origin, th, person),
                    {"offset_x": 0.0, "offset_y": 0.0, "offset_z": 0.1})


def _close(a, b, tol=1e-6):
    return all(math.isclose(x, y, abs_tol=tol) for x, y in zip(a, b, strict=True))


def _need_reference():
    if not (REFERENCE / "runs").is_dir():
        pytest.skip(f"the seed's reference data is not at {REFERENCE} (only in the development workspace)")


# ------------------------------------------------------------------------------------------ frame mapping


def test_points_map_by_scale_origin_and_table_height():
    f = _fmap()
    assert _close(f.point(-1.19, 1.235, -0.43), (0.0, 0.0, 0.75))  # the origin, on the table top
    # 1 m right, 0.5 m up, 1 m away from the user in the seed: scaled 0.6, Y up becomes our z
    assert _close(f.point(-0.19, 1.735, 0.57), (0.6, 0.6, 1.05))
    g = _fmap(scale=0.5, origin=(0.0, 0.0), th=0.7)
    assert _close(g.point(0.2, 1.335, -0.4), (0.1, -0.2, 0.75))


@pytest.mark.parametrize("scene", ["objects", "feeding"])
def test_the_seed_layout_lands_where_our_scene_puts_each_object(scene):
    """The mapping follows the scene definition: every object's seed (X, Z) maps onto its start position."""
    from skillcomposer.sim.scenes import build_scene

    built = build_scene(scene, seed=0)
    fs = scene_frame(scene)
    assert fs.scale == built.info.scale and fs.table_height == built.info.table_height
    f = FrameMap(SeedFrame(1.235, MOUTH, 0.05), fs)
    for obj in built.info.objects:
        x, y, _ = f.point(obj.unity[0], 1.3, obj.unity[1])
        assert _close((x, y), built.info.initial_positions[obj.name][:2]), obj.name


def test_relative_moves_scale_unless_the_prompt_states_the_distance():
    f = _fmap()
    rel = {"relative": True, "duration": 2.0}
    move = Call("move_to_position", {"x": 0.1, "y": 0.0, "z": 0.0, **rel})
    assert f.map_call(move).args["x"] == pytest.approx(0.06)
    assert f.map_call(move, stated_distances("move it 10cm to the right")).args["x"] == pytest.approx(0.1)
    up = f.map_call(Call("move_to_position", {"x": 0.0, "y": 0.2, "z": -0.3, **rel}))
    assert _close((up.args["x"], up.args["y"], up.args["z"]), (0.0, -0.18, 0.12))  # Y up -> z, Z -> y
    d = 0.2 / math.sqrt(2)  # "down and to the right by 20cm" written as one diagonal: its length is stated
    diag = f.map_call(Call("move_to_position", {"x": d, "y": -d, "z": 0.0, **rel}),
                      stated_distances("Move the gripper down and to the right by 20cm"))
    assert _close((diag.args["x"], diag.args["z"]), (d, -d))


def test_move_to_object_offsets_swap_axes_and_defaults_always_scale():
    f = _fmap()
    default = f.map_call(Call("move_to_object", {"name": "Can"}), stated_distances("Go 10cm above the can"))
    assert _close((default.args["offset_x"], default.args["offset_y"], default.args["offset_z"]), (0, 0, 0.06))
    above = f.map_call(Call("move_to_object", {"name": "Can", "offset_y": 0.2}),
                       stated_distances("Move 20cm above the blue can"))
    assert _close((above.args["offset_y"], above.args["offset_z"]), (0.0, 0.2))
    ahead = f.map_call(Call("move_to_object", {"name": "Plate", "offset_z": 0.1}))
    assert _close((ahead.args["offset_y"], ahead.args["offset_z"]), (0.06, 0.06))


def test_grasp_and_release_take_the_seed_defaults_then_scale():
    f = _fmap(scale=0.5)
    stated = stated_distances("move it to the right 50cm")
    assert f.map_call(Call("grasp_object", {"name": "Sphere"}), stated).args["lift_height"] == pytest.approx(0.25)
    lift = f.map_call(Call("grasp_object", {"name": "Cube1", "lift_height": 0.2}), stated_distances("lift 20 cm"))
    assert lift.args["lift_height"] == pytest.approx(0.2)
    rel = f.map_call(Call("release_object", {}))
    assert rel.args == {"lift_before_release": True, "lift_height": pytest.approx(0.05)}
    assert f.map_call(Call("release_object", {"lift_before_release": False})).args["lift_before_release"] is False


def test_the_seed_mouth_point_is_our_mouth_only_where_there_is_a_person():
    feed = _fmap(scale=0.5, person=True)
    at = feed.map_call(Call("move_to_position", {"x": -1.02, "y": 1.60, "z": -0.07, "duration": 3.0}))
    assert at == Call("move_to_object", {"name": "mouth", "offset_x": 0.0, "offset_y": 0.0, "offset_z": 0.1,
                                         "duration": 3.0})
    near = feed.map_call(Call("move_to_position", {"x": -1.00, "y": 1.62, "z": -0.07}))
    assert near.function == "move_to_object"
    assert _close((near.args["offset_x"], near.args["offset_z"]), (0.02, 0.12))  # the person is real size
    far = feed.map_call(Call("move_to_position", {"x": -1.02, "y": 1.40, "z": -0.07}))
    assert far.function == "move_to_position"
    assert _fmap().map_call(Call("move_to_position", {"x": -1.02, "y": 1.60, "z": -0.07})).function == \
        "move_to_position"


def test_relative_moves_at_the_mouth_keep_their_size_elsewhere_they_scale():
    feed = _fmap(scale=0.5, person=True)
    wipe = [Call("grasp_object", {"name": "Napkin"}),
            Call("move_to_position", {"x": -1.02, "y": 1.60, "z": -0.07}),
            Call("move_to_position", {"x": -0.03, "y": 0.0, "z": 0.0, "relative": True}),
            Call("move_to_position", {"x": 0.06, "y": 0.0, "z": 0.0, "relative": True}),
            Call("move_to_object", {"name": "Plate"}),
            Call("move_to_position", {"x": 0.06, "y": 0.0, "z": 0.0, "relative": True})]
    xs = [c.args.get("x") for c in feed.map_program(wipe, "Grasp the napkin and wipe the user's mouth")]
    assert xs[2:4] == [pytest.approx(-0.03), pytest.approx(0.06)] and xs[5] == pytest.approx(0.03)


def test_unknown_calls_and_non_numbers_pass_through_for_the_validator():
    f = _fmap()
    macro = Call("pick_and_place_object", {"name": "Orange", "x": -1.3})
    assert f.map_call(macro) == macro
    bad = Call("move_to_position", {"x": "left", "y": 1.3, "z": 0.0})
    assert f.map_call(bad) == bad
    odd = Call("move_to_position", {"x": 0.1, "y": 0.0, "z": 0.0, "relative": "yes"})
    assert f.map_call(odd) == odd


def test_stated_distances():
    assert stated_distances("Move 20cm above the blue can") == (0.2,)
    assert stated_distances("10 cm right, then 5cm left") == (0.1, 0.05)
    assert stated_distances("lift it 0.5 m, then 15 centimeters, then 30mm") == pytest.approx((0.5, 0.15, 0.03))
    assert stated_distances("Stack all 3 cubes") == ()


def test_scene_data_without_the_mapping_keys_is_refused_clearly():
    with pytest.raises(ValueError, match="origin_unity"):
        SceneFrame.from_scene_data({"scene": "x", "scale": 1.0, "table": {"height": 0.7}})


# ------------------------------------------------------------------------------------------ the seed's CSVs


def _write_csv(path: Path, rows: list[tuple[str, str]]) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["prompt", "code", "program_length", "macro_usage", "duration_seconds"])
        for prompt, code in rows:
            w.writerow([prompt, code, 1, 0, 1.0])
    return path


MULTILINE = ('{"function": "grasp_object", "args": {\n  "name": "Orange",\n  "lift_height": 0.5\n}}\n'
             '{"function": "release_object", "args": {}}')


def test_quirky_cells_read_and_map(tmp_path):
    suite = load_suite()
    f = _write_csv(tmp_path / "eval_x.csv", [
        ("Grab the green cube", ""),  # empty
        ("Sort objects by shape", "Here is a grouping of the objects by shape:\n- Cube1\n- Cube2"),  # prose
        ("Move the orange to the center of the table", MULTILINE),  # JSON over several lines
        ("Stack all the cubes", '[{"function": "move_to_object", "args": {"name": "Cube3"}}]'),  # a JSON list
        ("Grab the green cube", '{"function": "grasp_object", "args": {"name": "Cube1"}}'),  # repeated: first kept
        ("Give a strawberry to the user", "{}"),  # another scene's prompt: left out
        ("Dance", "{}"),  # not a benchmark prompt
    ])
    rows, unknown = read_seed_rows(f, suite, "objects")
    assert sorted(rows) == [1, 10, 18, 19] and rows[1].code == "" and rows[1].line == 1
    assert unknown == ["Give a strawberry to the user", "Dance"]
    coder = SeedReplayCoder(rows, _fmap(), "x/eval_x.csv", suite)
    assert coder.mapped_text(rows[1], "Grab the green cube") == ("", None)
    prose, mapped = coder.mapped_text(rows[18], "Sort objects by shape")
    assert prose.startswith("Here is a grouping") and mapped is None
    text, mapped = coder.mapped_text(rows[10], "Move the orange to the center of the table")
    assert json.loads(text) == mapped
    assert mapped[0] == {"function": "grasp_object", "args": {"name": "Orange", "lift_height": pytest.approx(0.3)}}
    assert mapped[1]["args"]["lift_before_release"] is True
    assert coder.mapped_text(rows[19], "Stack all the cubes")[1][0]["function"] == "move_to_object"


def test_earlier_wordings_and_curly_apostrophes_match(tmp_path):
    f = _write_csv(tmp_path / "eval_y.csv", [
        ("Put the apple on the plate and use the knife to cut it", "{}"),
        ("Put the fork up to the user\u2019s mouth", "{}"),
    ])
    rows, unknown = read_seed_rows(f, load_suite(), "feeding")
    assert sorted(rows) == [25, 32] and unknown == []


# ------------------------------------------------------------------------------------------ failure causes


@pytest.mark.parametrize("attempt, cause", [
    ({"parse_error": "the output is empty", "program": None}, "seed program wrong"),
    ({"program": [{}], "problems": ["call 2 (move_to_position): absolute target y = 0.4 is outside the workspace"]},
     "reach"),
    ({"program": [{}], "problems": ["call 1 (grasp_object): no object named 'Apple' in the scene"]},
     "seed program wrong"),
    ({"program": [{}], "dry_run": {"ok": False, "kind": "dropped", "reason": "Apple slipped out of the fingers"}},
     "slip"),
    ({"program": [{}], "dry_run": {"ok": False, "kind": "grasp_missed",
                                   "reason": "the grasp did not close on Banana: only one finger touches it"}},
     "one-finger"),
    ({"program": [{}], "dry_run": {"ok": False, "kind": "unreachable",
                                   "reason": "target z=0.765 is too low: the held Peach would go into the table"}},
     "refused placement"),
    ({"program": [{}], "dry_run": {"ok": False, "kind": "collision_person",
                                   "reason": "the robot touched the person with 42 N"}}, "hand-over"),
    ({"program": [{}], "dry_run": {"ok": False, "kind": "unreachable", "reason": "Crackers is out of reach"}},
     "reach"),
])
def test_failure_causes_from_the_trace(attempt, cause):
    from skillcomposer.bench.episodes import Episode

    ep = Episode("coder", "objects", 1, 1, "p", "c", False, "why", False, 1, 0, 0, 0.0, 0.0)
    assert failure_cause(ep, {"attempts": [attempt]})[0] == cause


def test_a_safety_refusal_is_its_own_cause_not_a_hand_over():
    from skillcomposer.bench.episodes import Episode

    err = ("no acceptable program after 1 tries; last problem: the safety check refused it: Knife ends 0.144 m "
           "closer to the person's head than it started")
    ep = Episode("coder", "feeding", 1, 23, "p", "c", False, "why", False, 1, 0, 0, 0.0, 0.0, error=err)
    assert failure_cause(ep, {"attempts": [{"program": [{}], "feedback": "x"}]})[0] == "safety refused"


def test_a_program_that_ran_to_its_end_takes_its_hand_review():
    from skillcomposer.bench.episodes import Episode

    ran = {"attempts": [{"program": [{}], "dry_run": {"ok": True},
                         "messages": [{"role": "replay", "seed_prompt": "Move leftmost fruit 15cm closer to me"}]}],
           "turn": {"expanded": []}}
    ep = Episode("coder+eval", "objects", 2, 8, "Move leftmost fruit 15cm closer to me", "c", False,
                 "Orange moved by (0.00, 0.15)", True, 1, 3, 0, 0.0, 0.0)
    cause, detail = failure_cause(ep, ran)
    assert cause == "seed program wrong" and "away from the user" in detail and "Orange moved" in detail
    unreviewed = replace(ep, prompt_id=7, prompt="Move rightmost banana to the left of the can")
    assert failure_cause(unreviewed, ran)[0] == "check"
    assert "the seed's run asked" in failure_cause(unreviewed, ran)[1]  # its wording differs from the prompt's
    slid = replace(ep, prompt_id=19, run=1, prompt="Stack all the cubes", reason="Cube3 is not on Cube2")
    assert failure_cause(slid, ran)[0] == "release misplaced"


def test_a_hand_over_that_ran_to_its_end_takes_its_review_one_stopped_on_the_person_does_not():
    from skillcomposer.bench.episodes import Episode

    handed = {"attempts": [{"program": [{}], "dry_run": {"ok": True}}],
              "turn": {"expanded": [{"function": "move_to_object", "args": {"name": "mouth"}},
                                    {"function": "release_object", "args": {}}]}}
    ep = Episode("coder+eval", "feeding", 3, 29, "Feed the strawberry closest to the ham to the user", "c", False,
                 "Strawberry3 is 56.7 cm from the mouth", True, 1, 5, 0, 0.0, 0.0)
    cause, detail = failure_cause(ep, handed)
    assert cause == "seed program wrong" and "Strawberry1" in detail and "56.7 cm" in detail
    assert failure_cause(replace(ep, run=1), handed)[0] == "hand-over"  # no review for run 1
    stopped = {"attempts": [{"program": [{}], "dry_run": {"ok": False, "kind": "collision_person",
                                                          "reason": "the robot touched the person with 42 N"}}]}
    assert failure_cause(ep, stopped)[0] == "hand-over"


# ------------------------------------------------------------------------------------------ through the session


def _seed_schemas(ref: Path) -> None:
    schemas = [{"name": fn, "parameters": {"properties": {k: {"default": v} for k, v in d.items()}}}
               for fn, d in SEED_DEFAULTS.items()]
    ref.mkdir(parents=True, exist_ok=True)
    (ref / "primitive_schemas.json").write_text(json.dumps(schemas), encoding="utf-8")


def _seed_reference(tmp_path: Path, rows: list[tuple[str, str]]) -> Path:
    ref = tmp_path / "reference"
    _write_csv(ref / "runs" / "eval_objects" / "eval_20260101_000000.csv", rows)
    _seed_schemas(ref)
    return ref


def test_a_small_replay_through_the_real_session(tmp_path):
    """Two seed programs run through validator, dry run and MuJoCo: the right one passes the check, the one that
    grabs the wrong cube fails it; a prompt without a seed row is recorded as such; resuming redoes nothing."""
    ref = _seed_reference(tmp_path, [
        ("Grab the green cube", '{"function": "grasp_object", "args": {"name": "Cube3"}}'),
        ("Move 20cm above the blue can", '{"function": "move_to_object", "args": {"name": "Can", "offset_y": 0.2}}'),
        ("Grab the medium-sized cube", '{"function": "grasp_object", "args": {"name": "Cube1"}}'),
    ])
    out = tmp_path / "out"
    plan = replace(replay_plan(out, ("coder+eval",), ("objects",), prompt_ids=(1, 2, 3, 4)), runs=1)
    stats = run_plan(plan, jobs=1, factory=ReplayFactory(str(ref)))
    assert stats["recorded"] == 4
    eps = {e.prompt_id: e for e in EpisodeLog(out / "episodes.jsonl").load()}
    assert eps[1].success and eps[2].success, (eps[1].reason, eps[2].reason)
    assert not eps[3].success and "Cube2" in eps[3].reason
    assert eps[1].llm == "seed-replay:eval_objects/eval_20260101_000000.csv"
    assert not eps[4].accepted and MISSING_ROW in (eps[4].error or "")
    trace = json.loads((out / eps[2].trace).read_text())
    assert trace["turn"]["program"][0]["args"]["offset_z"] == pytest.approx(0.2)  # a stated distance keeps size
    missing = missing_rows(ref, ("coder+eval",), ("objects",), load_suite())
    assert ("coder+eval", "objects", 1, 4) in missing
    report = write_replay_report(out, load_suite(), list(eps.values()), missing, "cmd").read_text()
    assert "0.96 ± 0.09" in report and "Cube2" in report
    assert run_plan(plan, jobs=1, resume=True, factory=ReplayFactory(str(ref)))["recorded"] == 0


def test_the_released_programs_replay_from_the_shared_reference(tmp_path):
    _need_reference()
    out = tmp_path / "out"
    fmap = frame_map(REFERENCE, "objects")
    assert fmap.seed.defaults["grasp_object"]["lift_height"] == 0.5  # read from the seed's own schema file
    plan = replay_plan(out, ("coder+eval",), ("objects",), prompt_ids=(1,))
    run_plan(plan, jobs=1, factory=ReplayFactory(str(REFERENCE)))
    eps = EpisodeLog(out / "episodes.jsonl").load()
    assert sorted(e.run for e in eps) == [1, 2, 3, 4, 5]
    assert len({e.llm for e in eps}) == 5 and all(e.llm.startswith("seed-replay:eval_objects/") for e in eps)
    assert all(e.success for e in eps), [e.reason for e in eps]  # every run grasps the green cube


def test_the_cli_replays_in_two_workers_resumes_and_refuses_bad_input(tmp_path, capsys):
    from skillcomposer.cli import main

    ref = tmp_path / "reference"
    for k in range(5):  # five runs, as the seed's folders hold; run 3 grabs the wrong cube
        cube = "Cube1" if k == 2 else "Cube3"
        _write_csv(ref / "runs" / "eval_objects" / f"eval_2026010{k + 1}_000000.csv",
                   [("Grab the green cube", f'{{"function": "grasp_object", "args": {{"name": "{cube}"}}}}')])
    _seed_schemas(ref)
    out = tmp_path / "out"
    args = ["bench", "--replay-reference", "coder+eval", "--scenes", "objects", "--prompts", "1", "--jobs", "2",
            "--reference", str(ref), "--out", str(out), "--no-progress"]
    assert main(args) == 0
    eps = sorted(EpisodeLog(out / "episodes.jsonl").load(), key=lambda e: e.run)
    assert [e.success for e in eps] == [True, True, False, True, True]
    report = (out / "replay.md").read_text()
    assert "0.80 ± 0.00" in report and "run 3 (eval_objects/eval_20260103_000000.csv)" in report
    from skillcomposer.bench.cli import _git_head

    if _git_head():  # a git checkout: the report names the commit the episodes ran at
        assert "its episodes ran at" in report
    assert (out / "table.md").exists()
    assert main([*args, "--resume"]) == 0
    assert len(EpisodeLog(out / "episodes.jsonl").load()) == 5
    capsys.readouterr()
    assert main(["bench", "--replay-reference", "full", "--reference", str(ref), "--out", str(tmp_path / "x")]) == 2
    assert "replay-reference" in capsys.readouterr().err
    assert main(["bench", "--replay-reference", "coder", "--reference", str(tmp_path / "none"),
                 "--out", str(tmp_path / "y")]) == 2
    assert "needs the seed's released runs" in capsys.readouterr().err


def test_the_hand_review_names_each_prompt_once_per_system():
    """A prompt listed twice under one system would silently drop the first list (YAML keeps the last key)."""
    from importlib import resources

    import yaml

    class Strict(yaml.SafeLoader):
        pass

    def mapping(loader, node, deep=False):
        keys = [loader.construct_object(k, deep=deep) for k, _ in node.value]
        dupes = sorted({k for k in keys if keys.count(k) > 1}, key=str)
        assert not dupes, f"listed twice under one key: {dupes} (line {node.start_mark.line + 1})"
        return yaml.SafeLoader.construct_mapping(loader, node, deep)

    Strict.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    text = resources.files("skillcomposer.bench").joinpath("data/replay_review.yaml").read_text("utf-8")
    review = yaml.load(text, Loader=Strict)
    for system, prompts in review.items():
        for pid, entries in prompts.items():
            runs = [r for e in entries for r in ([1, 2, 3, 4, 5] if e["runs"] == "all" else e["runs"])]
            assert len(runs) == len(set(runs)), f"{system} {pid}: a run reviewed twice"
            assert all(e["verdict"] in ("seed", "check", "body") and e["why"] for e in entries)
