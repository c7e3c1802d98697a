import argparse

import pytest

from skillcomposer.ui import cli


def parse(*argv):
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command")
    cli.register(sub)
    return p.parse_args(["ui", *argv])


def test_defaults_bind_localhost():
    a = parse()
    assert (a.host, a.port, a.scene, a.db, a.llm) == ("127.0.0.1", 7860, None, None, None)
    assert a.func is cli.cmd_ui


def test_flags():
    a = parse("--port", "8000", "--scene", "feeding", "--db", "x.db", "--llm", "offline", "--variant", "coder")
    assert (a.port, a.scene, a.db, a.llm, a.variant) == (8000, "feeding", "x.db", "offline", "coder")


def test_bad_scene_is_a_usage_error():
    with pytest.raises(SystemExit):
        parse("--scene", "mars")


def test_bad_port_says_so_before_starting_anything():
    from skillcomposer.core.errors import UsageError

    with pytest.raises(UsageError, match="not a TCP port"):
        cli.cmd_ui(parse("--port", "70000"))


def test_top_level_cli_has_the_ui_command():
    from skillcomposer.cli import build_parser

    a = build_parser().parse_args(["ui", "--port", "7999"])
    assert a.func is cli.cmd_ui and a.port == 7999


def test_a_port_in_use_is_a_usage_error_naming_the_flag():
    import socket

    from skillcomposer.core.errors import UsageError

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        with pytest.raises(UsageError, match=f"port {port} on 127.0.0.1 is in use.*--port"):
            cli.cmd_ui(parse("--port", str(port), "--llm", "offline"))
    cli.check_port_free("127.0.0.1", port)  # free again once it is closed


def test_an_unknown_host_is_a_usage_error():
    from skillcomposer.core.errors import UsageError

    with pytest.raises(UsageError, match="--host no-such-host.invalid"):
        cli.check_port_free("no-such-host.invalid", 7860)
