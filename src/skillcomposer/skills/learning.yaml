# Settings of the learner per validity mode (read by skills/learner.py `settings_for`).
# paper: the paper's system as it was (kept unchanged for the ablation).
# sequence: chosen on held-out figures (docs/results/skills.md, "Choosing the rules"): arity 7 compresses more on
#   training and held-out programs than 5; a macro without parameters must serve programs of two different
#   requests (min_sources), which on new requests (the benchmark split by prompt) does as well or better and keeps
#   replays of one program out of the library; generalising constants (generalize) changed nothing measurable.
# refresh: after a full run, relearning replays its macros on the grown corpus (skills/incremental.py) until the
#   corpus has grown by this fraction since; 0 searches every time (the paper's system).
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
