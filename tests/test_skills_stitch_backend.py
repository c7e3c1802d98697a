"""The Stitch wrapper: ranked candidates read from Stitch's own printout, rewriting, errors as StitchError."""

import pytest

from skillcomposer.skills import stitch_backend as sb

PROGS = [
    "(then (move_to_object s:Cube1 n:0.1) (then (grasp_object s:Cube1) (then (release_object b:false) END)))",
    "(then (move_to_object s:Cube2 n:0.1) (then (grasp_object s:Cube2) (then (release_object b:false) END)))",
    "(then (move_to_object s:Cube3 n:0.1) (then (grasp_object s:Cube3) (then (get_info null) END)))",
]


def test_parse_line_reads_a_candidate_and_ignores_everything_else():
    line = "3: utility: 2927 | final_cost: 4340 | 1.84x | uses: 6 | body: [fn_4 arity=3: (then (f #2) (then #1 #0))]"
    c = sb._parse_line(line)
    assert c == sb.Candidate(3, "fn_4", 3, "(then (f #2) (then #1 #0))", 2927, 4340, 6)
    assert sb._parse_line("Chose Invention fn_0: utility: 3835 | final_cost: 2219 | 3.59x | uses: 3 | body: [x]") is None
    assert sb._parse_line("Cost before: 7976") is None
    assert sb._parse_line("0: utility: x | final_cost: 1 | 1x | uses: 1 | body: [fn_0 arity=0: a]") is None


def test_candidates_are_ranked_best_first_and_named_after_previous_abstractions():
    step = sb.candidates(PROGS, max_arity=3, k=5, previous_abstractions=4)
    assert 1 < len(step.candidates) <= 5
    assert [c.rank for c in step.candidates] == list(range(len(step.candidates)))
    assert all(c.name == "fn_4" for c in step.candidates)
    utilities = [c.utility for c in step.candidates]
    assert utilities == sorted(utilities, reverse=True)
    best = step.candidates[0]
    assert best.body.startswith("(then (move_to_object #")
    assert step.best_rewritten is not None and step.best_rewritten[0].startswith("(fn_4 ")
    assert step.original_cost > 0


def test_rewrite_with_a_lower_ranked_candidate_uses_stitchs_own_body():
    step = sb.candidates(PROGS, max_arity=3, k=10, previous_abstractions=0)
    cand = step.candidates[-1]
    out = sb.rewrite(PROGS, cand)
    assert len(out.programs) == len(PROGS)
    assert out.original_cost == step.original_cost
    assert out.final_cost <= out.original_cost


def test_a_corpus_with_repeated_programs_is_rewritten_as_stitch_rewrites_it_whole():
    import stitch_core

    corpus = [PROGS[0], PROGS[1], PROGS[0], PROGS[2], PROGS[0], PROGS[1]]
    step = sb.candidates(corpus, max_arity=3, k=10, previous_abstractions=0)
    for cand in step.candidates:
        out = sb.rewrite(corpus, cand)
        whole = stitch_core.rewrite(corpus, [stitch_core.Abstraction(cand.name, cand.body, cand.arity)])
        assert out.programs == list(whole.rewritten)
        assert (out.original_cost, out.final_cost) == (whole.json["original_cost"], whole.json["final_cost"])


def test_candidates_leave_stdout_usable(capfd):
    sb.candidates(PROGS, max_arity=2, k=3, previous_abstractions=0)
    print("after")
    out = capfd.readouterr().out
    assert "utility" not in out and "after" in out


def test_bad_input_raises_stitch_error_with_the_reason():
    with pytest.raises(sb.StitchError, match="compress failed.*paren"):
        sb.candidates(["(a b"], max_arity=2, k=3, previous_abstractions=0)
    bad = sb.Candidate(0, "fn_0", 1, "(then #0", 0, 0, 0)
    with pytest.raises(sb.StitchError, match="rewrite with fn_0 failed"):
        sb.rewrite(PROGS, bad)


def test_empty_corpus_has_no_candidates():
    assert sb.candidates([], max_arity=2, k=3, previous_abstractions=0).candidates == []


_PLACE = "(then (move_to_object s:{0} n:0.2) (then (grasp_object s:{0}) (then (move_to_object s:Plate n:0.05) " \
    "(then (release_object b:false) END))))"
_STACK = "(then (get_info null) (then (move_to_object s:Cube2 n:0.1) (then (grasp_object s:Cube2) " \
    "(then (move_to_object s:Cube1 n:0.05) (then (release_object b:true) END)))))"
MIXED = PROGS + [_PLACE.format("Apple"), _PLACE.format("Peach"), _STACK]


def test_depth_first_numbering_is_the_order_stitchs_default_search_meets_the_variables():
    # as the least-cost hole order numbers it, and as the default (depth-first) order does
    assert sb.depth_first_numbering("(then (grasp_object #1 #0) (then #2 (then (release_object #3 n:0.1) #4)))") \
        == "(then (grasp_object #4 #3) (then #2 (then (release_object #1 n:0.1) #0)))"
    # a variable used twice keeps one number, given at its first visit (from the right)
    assert sb.depth_first_numbering("(then (f #0 #1) (then (g #2 #0) #3))") == "(then (f #1 #3) (then (g #2 #1) #0))"
    assert sb.depth_first_numbering("(then (f #1) #0)") == "(then (f #1) #0)"
    assert sb.depth_first_numbering("(then (f s:A) END)") == "(then (f s:A) END)"


def test_the_least_cost_hole_order_finds_the_best_the_default_search_finds():
    # The best is exact in any order (branch and bound); the later ranks are Stitch's heuristic list, the same on
    # the seed's corpora (40 each, measured) but not on every corpus: on this one each order has a few the other
    # lacks, all below the shared first ranks.
    default = {k: v for k, v in sb.DEFAULT_FLAGS.items() if k != "hole_choice"}
    assert sb.DEFAULT_FLAGS["hole_choice"] == "min-cost"
    for arity in (2, 3, 4):
        ours = sb.candidates(MIXED, max_arity=arity, k=30, previous_abstractions=0)
        theirs = sb.candidates(MIXED, max_arity=arity, k=30, previous_abstractions=0, flags=default)
        assert len(ours.candidates) > 5
        assert ours.candidates[0].body == theirs.candidates[0].body
        assert [c.utility for c in ours.candidates[:4]] == [c.utility for c in theirs.candidates[:4]]
        assert {c.body for c in ours.candidates[:4]} == {c.body for c in theirs.candidates[:4]}


def test_every_renumbered_body_rewrites_and_stitchs_best_rewrite_matches_its_own():
    step = sb.candidates(MIXED, max_arity=4, k=30, previous_abstractions=2)
    for cand in step.candidates:
        out = sb.rewrite(MIXED, cand)  # stitch's rewrite asserts it re-finds exactly this body
        assert out.final_cost <= out.original_cost
    best = step.candidates[0]
    assert best.arity >= 2
    assert step.best_rewritten == sb.rewrite(MIXED, best).programs


def test_renumbering_leaves_what_is_not_stitchs_numbering_alone():
    assert sb.depth_first_numbering("(then (f s:#x) END)") == "(then (f s:#x) END)"  # a '#' in a name only
    # moving the arguments of the best's calls: every call of it, nested ones too; another shape gives None
    order = [1, 0]  # old #0 is new #1
    assert sb._args_moved(sb.parse_term("(then (fn_3 a b) (fn_3 c d))"), "fn_3", order) == \
        sb.parse_term("(then (fn_3 b a) (fn_3 d c))")
    assert sb._args_moved(sb.parse_term("(then (fn_3 a) END)"), "fn_3", order) is None


def test_the_sequence_grammar_lets_variables_stand_for_values_and_the_rest_of_a_chain_only():
    grammar = sb.sequence_grammar(["grasp_object", "release_object"], {"fn_0": (3, 2), "fn_1": (2, None),
                                                                       "fn_2": (0, None)})
    assert grammar == {
        "S": {"then": ["C", "S"], "fn_0": ["A", "A", "S"], "fn_1": ["A", "A"]},  # a nullary one is a leaf
        "C": {"grasp_object": ["A"], "release_object": ["A"]},
        "A": {},
    }


def test_a_grammar_file_is_not_given_where_its_path_would_be_split(monkeypatch, tmp_path):
    import tempfile

    spaced = tmp_path / "a b"
    spaced.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(spaced))
    with sb._grammar_file({"S": {}}) as path:
        assert path is None  # the binding splits Stitch's options at spaces
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    with sb._grammar_file({"S": {}}) as path:
        assert path is not None and path.startswith(str(tmp_path))


def test_a_rewrite_hands_stitch_only_the_programs_a_body_can_match(monkeypatch):
    import stitch_core

    corpus = MIXED + [PROGS[0]]
    step = sb.candidates(corpus, max_arity=3, k=10, previous_abstractions=0)
    handed = []
    real = stitch_core.rewrite

    def recording(programs, abstractions, **kw):
        handed.append(list(programs))
        return real(programs, abstractions, **kw)

    monkeypatch.setattr(stitch_core, "rewrite", recording)
    skipped_some = False
    for cand in step.candidates:
        handed.clear()
        out = sb.rewrite(corpus, cand)
        whole = real(corpus, [stitch_core.Abstraction(cand.name, cand.body, cand.arity)])
        assert out.programs == list(whole.rewritten)
        assert (out.original_cost, out.final_cost) == (whole.json["original_cost"], whole.json["final_cost"])
        given = handed[0] if handed else []
        skipped_some |= len(given) < len(set(corpus))
        assert all(p in corpus for p in given) and len(set(given)) == len(given)
    assert skipped_some  # some body's symbols are missing from some program: those were not handed over
