"""The replay report's failure causes (bench/replay_report.py): a stop the body made takes a hand review only
where the review says the program asked for the impossible."""

from __future__ import annotations

from dataclasses import replace

from skillcomposer.bench.episodes import Episode
from skillcomposer.bench.replay_report import failure_cause


def test_a_stop_the_body_made_takes_a_review_only_where_it_is_marked_stopped():
    """12 run 2 lowers the apple 18 cm into the table: refused as a placement, and reviewed (marked `stopped`)
    as the seed's program aiming through the table; an unmarked review (8's) does not explain a stop."""
    refused = {"attempts": [{"program": [{}], "dry_run": {
        "ok": False, "kind": "unreachable", "function": "move_to_position",
        "reason": "target z=0.589 is too low: the held Apple would go 18.5 cm into the Table"}}]}
    ep = Episode("coder+eval", "objects", 2, 12, "Pick up the apple and throw it on the ground", "c", False,
                 "why", False, 1, 3, 0, 0.0, 0.0)
    cause, detail = failure_cause(ep, refused)
    assert cause == "seed program wrong" and "it stopped (refused placement)" in detail and "18.5 cm" in detail
    unmarked = replace(ep, variant="coder+eval", prompt_id=8, prompt="Move leftmost fruit 15cm closer to me")
    assert failure_cause(unmarked, refused)[0] == "refused placement"
