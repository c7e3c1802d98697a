"""The command line of the study room: `ui --study` refuses a bad study file before serving anything (exit 2);
`study` is a registered command."""

from __future__ import annotations

from skillcomposer.cli import build_parser, main


def test_ui_study_bad_file_is_a_usage_error(tmp_path, capsys):
    assert main(["ui", "--study", str(tmp_path / "missing.yaml"), "--llm", "offline"]) == 2
    assert "no such study file" in capsys.readouterr().err
    bad = tmp_path / "one.yaml"
    bad.write_text("conditions: [{name: A, variant: coder}]\ntasks: [{scene: feeding, instruction: x}]\n")
    assert main(["ui", "--study", str(bad), "--llm", "offline"]) == 2
    assert "at least two" in capsys.readouterr().err


def test_study_command_is_registered():
    sub = build_parser()._subparsers._group_actions[0]
    assert "study" in sub.choices and sub.choices["study"].get_default("placeholder") is None
    assert main(["study"]) == 2
