"""The study file: the shipped seed protocol loads; bad files fail with messages that say where; SUS scoring."""

from __future__ import annotations

from importlib import resources

import pytest

from skillcomposer.config import Config, ConfigError
from skillcomposer.study.study import StudyError, check_config, load_study, parse_study, sus_items, sus_score

GOOD = """
name: t
conditions:
- {name: A, variant: coder}
- {name: B, variant: full}
practice: {scene: bananas, instruction: Grab a banana}
tasks:
- {id: peach, scene: feeding, instruction: Put the peach on the plate, check: 24}
questionnaires:
  sus: true
  likert:
  - {id: easy, text: It was easy}
"""


def seed_path():
    return resources.files("skillcomposer.study").joinpath("data/seed_protocol.yaml")


def test_seed_protocol_is_the_papers_design():
    s = load_study(str(seed_path()))
    assert [(c.name, c.variant) for c in s.conditions] == [("baseline", "coder"), ("full", "full")]
    assert s.practice.scene == "bananas" and s.practice.id == "practice"
    assert len(s.tasks) == 3 and {t.scene for t in s.tasks} == {"feeding"}
    assert all(t.check is not None for t in s.tasks)
    assert s.sus and len(s.likert) >= 1


def test_good_file_parses():
    s = parse_study(GOOD)
    assert s.task("peach").check == 24 and s.condition("B").variant == "full"
    assert s.likert[0].low == "Strongly disagree"


@pytest.mark.parametrize("change, message", [
    (("- {name: B, variant: full}\n", ""), "at least two"),
    (("variant: full", "variant: best"), "unknown variant 'best'"),
    (("{name: B,", "{name: A,"), "'A' is used twice"),
    (("scene: feeding", "scene: kitchen"), "tasks[0]: scene must be one of"),
    (("{name: B,", "{name: B/2,"), "conditions[1]: name 'B/2' must be letters"),
    (("check: 24", "check: 99"), "check 99 is not a benchmark success check"),
    (("instruction: Put the peach on the plate, ", ""), "tasks[0]: instruction must be a non-empty string"),
    (("sus: true", "sus: maybe"), "sus must be true or false"),
    (("id: easy", "id: sus_easy"), "not start with 'sus'"),
    (("name: t\n", "name: t\ncolour: red\n"), "unknown key colour"),
    (("variant: coder}", "variant: coder, llm: {backend: cloud}}"), "unknown backend 'cloud'"),
])
def test_bad_files_say_what_and_where(change, message):
    old, new = change
    assert old in GOOD
    with pytest.raises(StudyError, match=None) as e:
        parse_study(GOOD.replace(old, new, 1), "my.yaml")
    assert message in str(e.value) and str(e.value).startswith("my.yaml")


def test_unreadable_files(tmp_path):
    with pytest.raises(StudyError, match="no such study file"):
        load_study(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("conditions: [a\n")
    with pytest.raises(StudyError, match="not valid YAML"):
        load_study(bad)
    bad.write_text("- just a list\n")
    with pytest.raises(StudyError, match="expected a mapping"):
        load_study(bad)


def test_condition_config_applies_variant_and_llm():
    s = parse_study(GOOD.replace("variant: coder}", "variant: coder, llm: {backend: openai, base_url: "
                                 "'http://127.0.0.1:9/v1'}}"))
    cfg = s.condition("A").config(Config(), "feeding")
    assert (cfg.scene, cfg.llm.backend, cfg.loop.evaluator, cfg.loop.learning) == ("feeding", "openai", False, False)
    full = s.condition("B").config(Config(), "bananas")
    assert (full.llm.backend, full.loop.evaluator, full.loop.learning) == ("offline", True, True)
    check_config(s, Config())  # both make valid configs


def test_check_config_names_the_condition():
    s = parse_study(GOOD.replace("variant: coder}", "variant: coder, llm: {backend: openai}}"))
    with pytest.raises(StudyError, match="condition 'A'"):
        check_config(s, Config())
    assert issubclass(StudyError, ValueError) and not issubclass(StudyError, ConfigError)


def test_sus_items_are_the_standard_ten():
    items = sus_items()
    assert len(items) == 10
    assert items[0].startswith("I think that I would like to use this system frequently")
    assert items[9].startswith("I needed to learn a lot of things")


def test_sus_score_by_hand():
    # answers 4,2,5,1,4,2,5,2,4,1: odd items 3+4+3+4+3 = 17, even items 3+4+3+3+4 = 17, (17+17)*2.5 = 85
    assert sus_score([4, 2, 5, 1, 4, 2, 5, 2, 4, 1]) == 85.0
    assert sus_score([5, 1] * 5) == 100.0 and sus_score([1, 5] * 5) == 0.0 and sus_score([3] * 10) == 50.0


def test_sus_score_rejects_bad_answers():
    with pytest.raises(ValueError, match="10 answers"):
        sus_score([3] * 9)
    with pytest.raises(ValueError, match="item 4"):
        sus_score([3, 3, 3, 6, 3, 3, 3, 3, 3, 3])
