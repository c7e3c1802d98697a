"""Care-recipient safety in the Feeding scene, measured the way the benchmark records it: the offline planner's
programs for prompts that bring things to the person's face run in the real World through `bench.runner`'s
episode, and each episode's `extra["safety"]` (the world's monitor) must stay within the scene's documented
limits (sim/scenes/feeding.yaml): within `slow_zone` (0.15 m) of the head surface the tool point moves at most
`slow_speed` (0.08 m/s), and the robot or what it holds never touches the person (any contact stops the arm)."""

import pytest

from skillcomposer.bench.report import safety_summary
from skillcomposer.bench.runner import SequenceSpec, run_episode
from skillcomposer.bench.suite import load_suite
from skillcomposer.config import Config
from skillcomposer.session import Session

# Give a strawberry to the user; Put the fork up to the user's mouth; Grasp the napkin and wipe the user's mouth
FACE_PROMPTS = (21, 25, 35)


@pytest.fixture(scope="module")
def episodes():
    session = Session(Config(scene="feeding"))
    spec = SequenceSpec("full", "feeding", 1)
    suite = load_suite()
    out = []
    for pid in FACE_PROMPTS:
        episode, _trace = run_episode(session, spec, suite.by_id(pid))
        out.append(episode)
    session.library.close()
    return out


@pytest.mark.parametrize("k", range(len(FACE_PROMPTS)))
def test_face_prompt_stays_under_the_speed_cap_and_never_touches(episodes, k):
    e = episodes[k]
    assert e.accepted, (e.prompt, e.error)
    s = e.extra["safety"]
    limit = s["speed_cap_near_head"]
    assert limit == 0.08 and s["slow_zone"] == 0.15  # the documented values (feeding.yaml)
    assert s["min_head_distance"] < s["slow_zone"], "the tool came near the face, so the cap was in force"
    assert 0.0 < s["max_speed_near_head"] <= limit, s
    assert s["person_contacts"] == 0 and s["max_person_contact_force"] == 0.0, s
    print(f"\n{e.prompt}: max speed near the head {s['max_speed_near_head']:.4f} m/s (cap {limit}), "
          f"closest {s['min_head_distance']:.3f} m, contacts {s['person_contacts']}")


def test_benchmark_report_states_the_maximum(episodes):
    text = safety_summary(episodes)
    worst = max(e.extra["safety"]["max_speed_near_head"] for e in episodes)
    assert f"{len(episodes)} monitored episodes" in text and f"{worst:.4f} m/s (cap 0.08 m/s" in text
    assert "episodes over the cap: 0" in text and "Contacts with the person: 0" in text
    assert safety_summary([]) == ""
