"""The web page's exposure, on a real `skillcomposer ui` server: it listens on 127.0.0.1 only unless told
otherwise, and with --auth / SKILLCOMPOSER_UI_AUTH nothing but the sign-in page answers without the password."""

import io
import urllib.error
import urllib.parse
import urllib.request
from contextlib import redirect_stderr

import pytest
from ui_server import listening_addresses, ui_server

from skillcomposer.core.errors import UsageError

pytest.importorskip("gradio")
from skillcomposer.ui.cli import parse_auth

LOOPBACK_HEX = {"0100007F", "00000000000000000000000001000000"}  # 127.0.0.1 and ::1 as /proc/net/tcp shows them


def status_of(url, data=None, headers=None):
    req = urllib.request.Request(url, data=data, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, r.headers
    except urllib.error.HTTPError as e:
        return e.code, e.headers


def test_parse_auth():
    assert parse_auth(None) is None and parse_auth("") is None
    assert parse_auth("alice:pa:ss") == ("alice", "pa:ss")  # a password may hold ':'
    for bad in ("alice", ":pw", "alice:", " :pw"):
        with pytest.raises(UsageError, match="USER:PASS"):
            parse_auth(bad)


def test_exposed_without_auth_warns(monkeypatch):
    """--host 0.0.0.0 without --auth says so on stderr before serving (launch is stubbed: nothing binds)."""
    from skillcomposer import cli
    from skillcomposer.ui import page

    seen = {}
    monkeypatch.setattr(page, "launch", lambda config, **kw: seen.update(kw))
    err = io.StringIO()
    with redirect_stderr(err):
        assert cli.main(["ui", "--host", "0.0.0.0", "--port", "7999"]) == 0
    assert "warning: anyone who can reach 0.0.0.0:7999" in err.getvalue() and seen["auth"] is None
    err = io.StringIO()
    with redirect_stderr(err):
        assert cli.main(["ui", "--host", "0.0.0.0", "--port", "7999", "--auth", "u:p"]) == 0
    assert "warning" not in err.getvalue() and seen["auth"] == ("u", "p")


@pytest.mark.slow
def test_default_bind_is_loopback_and_auth_guards_everything(tmp_path):
    with ui_server(tmp_path, env_extra={"SKILLCOMPOSER_UI_AUTH": "alice:s3cr:et"}) as (url, _proc):
        port = urllib.parse.urlparse(url).port
        addrs = listening_addresses(port)
        assert addrs and addrs <= LOOPBACK_HEX, f"listening on {addrs}, not only on loopback"
        # without signing in: the page is the sign-in form, the app's config and API refuse
        assert status_of(url + "config")[0] == 401
        assert status_of(url + "gradio_api/info")[0] == 401
        bad = urllib.parse.urlencode({"username": "alice", "password": "wrong"}).encode()
        assert status_of(url + "login", bad)[0] in (400, 401)
        good = urllib.parse.urlencode({"username": "alice", "password": "s3cr:et"}).encode()
        code, headers = status_of(url + "login", good)
        assert code == 200
        cookies = "; ".join(c.split(";", 1)[0] for c in headers.get_all("set-cookie") or [])
        assert status_of(url + "config", headers={"Cookie": cookies})[0] == 200
        from gradio_client import Client

        with pytest.raises(Exception):  # noqa: B017 -- gradio_client raises its own types for a 401
            Client(url, verbose=False)
        client = Client(url, auth=("alice", "s3cr:et"), verbose=False)
        chat = client.predict(api_name="/on_load")[0]
        assert chat == []  # a fresh tab, served after signing in
    assert "sign-in required" in (tmp_path / "server.log").read_text()
