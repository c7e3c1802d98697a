"""`skillcomposer study export`: the records of a study page as CSV, Markdown, statistics and a plot."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from ..config import Config
from ..core.errors import UsageError

# `.study` (the study file, which `.export` reads too) is imported where it is used: its success checks load the
# simulator, and the root CLI imports this module before `ui` has chosen MuJoCo's GL backend.


def register(subparsers) -> None:
    p = subparsers.add_parser("study", help="user studies: export what `skillcomposer ui --study` recorded",
                              description="Run a study with `skillcomposer ui --study STUDY.yaml --study-out DIR`; "
                              "export its records with `skillcomposer study export`.")
    sub = p.add_subparsers(dest="study_command", metavar="ACTION")
    ex = sub.add_parser("export", help="per-participant CSV, the summary table, statistics and a plot",
                        description="Write participants/<id>.csv, prompts.csv, summary.csv/.md (success rate, "
                        "prompts and task time per condition x task), questionnaire.csv/.png and stats.csv "
                        "(paired t-test, Cohen's d).")
    ex.add_argument("--study", required=True, help="the study file the page ran")
    ex.add_argument("--data", required=True, help="the folder the page wrote (its --study-out)")
    ex.add_argument("--out", required=True, help="folder to write the exported files to")
    ex.set_defaults(func=cmd_export)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def cmd_export(args: argparse.Namespace) -> int:
    from .export import export
    from .study import StudyError, load_study

    try:
        study = load_study(args.study)
        files = export(study, args.data, args.out)
    except StudyError as e:
        raise UsageError(str(e)) from None
    for f in files:
        print(f)
    return 0


def study_loader(path: str, config: Config, out_dir: str) -> Callable[..., None]:
    """What `ui --study` serves (ui/cli.py's StudyLoader): the study file checked now (a bad one is a usage error,
    exit 2), and a function that serves its page with the server options."""
    from .study import StudyError, check_config, load_study

    try:
        study = load_study(path)
        check_config(study, config)
    except StudyError as e:
        raise UsageError(str(e)) from None

    def serve(**options) -> None:
        from .page import launch_study  # gradio and the simulator load only when the page is served

        print(f"study {study.name!r}: {len(study.conditions)} conditions, {len(study.tasks)} tasks; "
              f"records in {out_dir}")
        launch_study(config, study, out_dir, **options)

    return serve
