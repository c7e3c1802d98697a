# Settings of the learner per validity mode (read by skills/learner.py `settings_for`).
# paper: the paper's system as it was (kept unchanged for the ablation).
# sequence: chosen on held-out figures (docs/results/skills.md, "Choosing the rules"): arity 8 and a beam of 3
#   over the first macro (each of the first three candidates the rules take, run greedily to the end; the one
#   leaving the smallest corpus is kept) compress the seed's runs 1-3 to 2.51x / 2.52x / 2.06x (objects / feeding
#   / both; 2.48x / 2.47x / 2.06x at arity 7 without a beam) and their held-out runs 4-5 as well or better
#   (1.97x / 2.16x / 1.93x against 1.97x / 2.14x / 1.86x); arity 8 alone gains on objects, the beam on feeding.
#   The beam runs three greedy searches after the first step (a search from scratch on the seed's corpora
#   0.6 / 0.6 / 1.5 s, docs/results/skills.md "Relearn speed"); warm starts do not use it. Arities 10 and 12
#   gain on objects and lose on the benchmark's held-out seeds (3.08x -> 2.85x). Arity 7 compresses more than
#   5; a macro without parameters must serve programs of two different requests (min_sources), which on new
#   requests (the benchmark split by prompt) does as well or better and keeps replays of one program out of the
#   library; generalising constants (generalize) changed nothing measurable.
# refresh: after a full run, relearning replays its macros on the grown corpus (skills/incremental.py) until the
#   corpus has grown by this fraction since; 0 searches every time (the paper's system).
# keep, research: past `refresh`, the first `keep` (a fraction) of the last run's macros are kept as its first
#   choices and only the rest is searched again (skills/incremental.py `warm_start`), until the corpus has grown by
#   `research` since the last search from scratch. The first macros are the corpus's broad patterns and the
#   first Stitch steps, on programs not yet rewritten, most of a search's time; measured with the last run at
#   87% of each seed corpus and of 1,000 synthetic programs: keeping 1-4 of 10 gives the ratio of a search from
#   scratch on every corpus (both: 2.00x against 1.98x), 5 loses up to 0.01, 6 up to 0.03 (docs/results/skills.md).
paper:
  max_arity: 5
  beam: 1
  lookahead: 1
  generalize: null
  min_sources: 1
  complete_vectors: false
  distinct: prompt
  queries: []
  canonical_numbers: false
  refresh: 0.0
  keep: 0.0
  research: 0.0
sequence:
  max_arity: 8
  beam: 3
  lookahead: 1
  generalize: null
  min_sources: 2
  complete_vectors: true
  distinct: objects
  queries: [get_info]
  canonical_numbers: true
  refresh: 0.1
  keep: 0.4
  research: 1.0
