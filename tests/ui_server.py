"""Start a real `skillcomposer ui` server on a free loopback port for a test, and stop it (tests only)."""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
START_WAIT_S = 300  # a loaded 2-core machine; nothing here asserts a speed


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def ui_server(tmp: Path, *args: str, env_extra: dict[str, str] | None = None):
    """Yields (url, process). Extra CLI args after the defaults (offline planner, objects, a library in tmp)."""
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SKILLCOMPOSER_", "OPENAI_"))}
    env.update(GRADIO_ANALYTICS_ENABLED="False", MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"), HOME=str(tmp))
    env.update(env_extra or {})
    cmd = [sys.executable, "-m", "skillcomposer.cli", "ui", "--port", str(port), "--scene", "objects",
           "--db", str(tmp / "library.db"), "--llm", "offline", *args]
    url = f"http://127.0.0.1:{port}/"
    with open(tmp / "server.log", "w+", encoding="utf-8") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
        try:
            _wait(proc, log, url)
            yield url, proc
        finally:
            proc.terminate()
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def _wait(proc, log, url: str) -> None:
    deadline = time.monotonic() + START_WAIT_S
    while True:
        if proc.poll() is not None:
            log.seek(0)
            pytest.fail(f"`skillcomposer ui` exited with {proc.returncode}:\n{log.read()[-3000:]}")
        try:
            with urllib.request.urlopen(url, timeout=2) as r:
                if r.status == 200:
                    return
        except urllib.error.HTTPError:
            return  # it answers (a sign-in page, say)
        except OSError:
            pass
        if time.monotonic() > deadline:
            pytest.fail("`skillcomposer ui` did not start serving")
        time.sleep(0.3)


def listening_addresses(port: int) -> set[str]:
    """Local addresses (hex, as /proc/net/tcp{,6} show them) with a socket listening on `port`."""
    out = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            addr, hexport = f[1].split(":")
            if int(hexport, 16) == port and f[3] == "0A":  # 0A = LISTEN
                out.add(addr)
    return out


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")
