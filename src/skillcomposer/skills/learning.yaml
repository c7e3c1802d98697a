# Settings of the learner per validity mode (read by skills/learner.py `settings_for`).
# paper: the paper's system as it was (kept unchanged for the ablation).
# sequence: chosen on held-out figures (docs/results/skills.md, "Choosing the rules"): arity 7 compresses more on
#   training and held-out programs than 5; a macro without parameters must serve programs of two different
#   requests (min_sources), which on new requests (the benchmark split by prompt) does as well or better and keeps
#   replays of one program out of the library; generalising constants (generalize) changed nothing measurable.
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
  max_arity: 7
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
