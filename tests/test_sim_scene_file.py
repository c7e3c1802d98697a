"""A scene of one's own (`--scene FILE.yaml`): built from a file in the format of sim/scenes/objects.yaml, run
with real physics; a file that cannot be a scene is one line naming the file and what is wrong."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from skillcomposer.config import ConfigError
from skillcomposer.sim.scenes import SceneFileError, build_scene

OBJECTS_YAML = Path(__file__).resolve().parents[1] / "src" / "skillcomposer" / "sim" / "scenes" / "objects.yaml"


def own_scene(tmp_path: Path, keep=("Cube1", "Cube2", "Apple"), rename=None) -> Path:
    data = yaml.safe_load(OBJECTS_YAML.read_text())
    data["scene"] = "my_table"
    data["objects"] = [o for o in data["objects"] if o["name"] in keep]
    for o in data["objects"]:
        o["name"] = (rename or {}).get(o["name"], o["name"])
    path = tmp_path / "my_table.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_a_scene_file_builds_a_world_the_planner_and_physics_work_in(tmp_path):
    from skillcomposer.planner.core import OfflinePlanner
    from skillcomposer.sim.world import World

    world = World(str(own_scene(tmp_path, rename={"Cube1": "RedBlock"})))
    info = world.get_info()
    assert sorted(o["name"] for o in info["objects"]) == ["Apple", "Cube2", "RedBlock"]
    reading = OfflinePlanner().interpret("put the apple on the red block", info)
    assert reading.program, reading.refusal
    assert world.run(reading.program).ok
    assert world.state()["objects"]["Apple"]["resting_on"] == "RedBlock"


@pytest.mark.parametrize("content, words", [
    (b"\x97\x00 not text", "cannot read it"),
    (b"table: [1,\n", "cannot read it"),
    (b"- 1\n- 2\n", "not a scene"),
])
def test_a_file_that_is_not_a_scene_says_so_in_one_line(tmp_path, content, words):
    path = tmp_path / "broken.yaml"
    path.write_bytes(content)
    with pytest.raises(SceneFileError) as e:
        build_scene(str(path))
    assert words in str(e.value) and str(path) in str(e.value) and "\n" not in str(e.value)
    assert isinstance(e.value, ConfigError)  # the CLI's exit 2, one line


def test_a_scene_missing_a_part_names_it(tmp_path):
    path = own_scene(tmp_path)
    data = yaml.safe_load(path.read_text())
    del data["table"]
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(SceneFileError, match="missing 'table'"):
        build_scene(str(path))
