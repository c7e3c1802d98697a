"""The results table's pattern detectors, and one real row on the seed's data."""

from pathlib import Path

import pytest

from skillcomposer.program.model import Call, ParamRef
from skillcomposer.skills.report import (
    corpus_files,
    is_hand_to_user,
    is_pick_and_place,
    is_place_on_plate,
    markdown,
)

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"
P = ParamRef("name")
GRASP = Call("grasp_object", {"name": P})
RELEASE = Call("release_object", {})


def test_detectors():
    plate = Call("move_to_object", {"name": "Plate"})
    mouth = Call("move_to_object", {"name": "mouth"})
    seed_user = Call("move_to_position", {"x": -1.02, "y": 1.6, "z": -0.07, "relative": False})
    assert is_pick_and_place([GRASP, plate, RELEASE]) and not is_pick_and_place([GRASP, RELEASE])
    assert is_place_on_plate([plate, RELEASE]) and not is_place_on_plate([Call("move_to_object", {"name": P}), RELEASE])
    assert is_hand_to_user([GRASP, mouth]) and is_hand_to_user([GRASP, seed_user, RELEASE])
    assert not is_hand_to_user([mouth, GRASP])
    assert not is_hand_to_user([GRASP, Call("move_to_position", {"x": -1.02, "y": 1.6, "z": -0.07, "relative": True})])


def test_corpus_files_and_markdown_on_the_reference():
    if not REFERENCE.is_dir():
        pytest.skip(f"reference data not found at {REFERENCE}")
    files = corpus_files(REFERENCE, "feeding")
    assert files and all(f.name.startswith("eval_") for f in files)
    from skillcomposer.skills.report import Row

    row = Row("feeding", "sequence", 10, 1, 2.5, 2.6, 2.0, 20, 10, ["a"], ["a"], [], ["a"], True, 0.5)
    text = markdown([row], REFERENCE)
    assert "| feeding | sequence | 10 | 2.50x | 2.60x | 20 -> 10 (2.00x) | 1 | yes (`a`) | no | yes (`a`) | yes |" in text


def test_table_command_on_a_small_copy_of_the_reference(tmp_path, capsys):
    if not REFERENCE.is_dir():
        pytest.skip(f"reference data not found at {REFERENCE}")
    import shutil

    from skillcomposer.skills.cli import main

    shutil.copy(REFERENCE / "primitive_schemas.json", tmp_path / "primitive_schemas.json")
    for env in ("objects", "feeding"):
        src = min((REFERENCE / "runs" / f"none_{env}").glob("eval_*.csv"))
        dst = tmp_path / "runs" / f"none_{env}"
        dst.mkdir(parents=True)
        shutil.copy(src, dst / src.name)
    out = tmp_path / "skills.md"
    assert main(["table", "--reference", str(tmp_path), "--out", str(out), "--no-benchmark"]) == 0
    text, held = out.read_text().split("## Held-out evaluation")
    rows = [line for line in text.splitlines() if line.startswith(("| objects", "| feeding", "| both"))]
    assert len(rows) == 6 and all(line.split("|")[11].strip() == "yes" for line in rows)
    # one run per scene in the copy: learning on run 1 and testing on runs 4-5 finds nothing to test, honestly
    held_rows = [line for line in held.splitlines() if line.startswith(("| objects", "| feeding", "| both"))]
    assert len(held_rows) == 6 and all(line.split("|")[12].strip() == "yes" for line in held_rows)
    assert main(["table", "--reference", str(tmp_path / "nope")]) == 2
