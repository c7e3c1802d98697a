"""Any text gives a program or a refusal, never an exception (property test over the lexicon's own words)."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from planner_scenes import scene

from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.program.validate import SceneFacts, validate

PLANNER = OfflinePlanner()
VOCAB = sorted({" ".join(k) for k in PLANNER.lex.phrases} | {"Cube1", "banana 2", "20", "cm", "torch", ",", "."})
INFO = scene("feeding")
FACTS = SceneFacts(tuple(o["name"] for o in INFO["objects"]), (-1.0, -1.0, 0.0), (1.0, 1.0, 2.0))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(VOCAB), min_size=1, max_size=9))
def test_never_raises_and_programs_validate(ws):
    r = PLANNER.interpret(" ".join(ws), INFO)
    assert (r.program is None) != (r.refusal is None)
    if r.program is not None:
        assert validate(r.program, SchemaStore(), FACTS) == []
