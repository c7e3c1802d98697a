"""Skills: online macro learning with Stitch over accepted programs, and the library that keeps them.

- `stitch_backend`: the only module that talks to stitch_core (ranked candidates, rewriting).
- `terms`: programs as Stitch terms in the shared s-expression format (`program.sexpr`).
- `learner`: our outer loop (validity modes "paper" and "sequence"), producing `LearnResult`.
- `macro_schema`, `naming`: learned macros as function schemas, documented (Documenter or offline fallback).
- `library`: `SkillLibrary` over SQLite: corpus, macros with history, learning runs, export/import.
- `retrieval`: the most relevant macros for a request when they exceed a prompt budget.
- `corpus`, `report`, `cli`: corpus files, the results table, `skillcomposer skills ...`.
"""
