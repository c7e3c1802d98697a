"""Four browser sessions at once on one real `skillcomposer ui` server (offline planner, real worlds, SQLite
library), each driven through Gradio's own client with its live camera stream open, for a bounded time.

No cross-talk: each session picks up its own object and undoes it, over and over, while the others do the
same with theirs. If two sessions shared a world, a grasp would meet another session's object in the gripper
(the program would need a release first or fail) and undo would say there was nothing to undo; if they shared a
conversation, a chat would hold another session's prompts. Every turn must be exactly `grasp_object(name=own)`,
accepted, and every undo must restore. Memory: the server's RSS may not grow by more than RSS_GROWTH_MB after
the first round (each session's world and renderer exist by then). The frame rate each session's camera
received under this load is printed, not asserted.

The server runs with MALLOC_ARENA_MAX=2. With glibc's default (an arena per allocating thread: a camera and a
turn thread per tab) its RSS grew +155 to +175 MB in 100 s here although nothing leaked: the same run with 2
arenas grew +3 MB, and a Session alone (learning on) stayed flat over 40 turns. Serve the page with that
setting; the test holds the server to it.
"""

import html
import os
import re
import threading
import time

import pytest
from ui_server import rss_mb, ui_server

pytestmark = pytest.mark.slow
pytest.importorskip("gradio_client")

SESSIONS = {"a": "Sphere", "b": "Apple", "c": "Orange", "d": "Can"}
LOAD_SECONDS = float(os.environ.get("SKILLCOMPOSER_LOAD_SECONDS", "100"))  # the driving phase; bounded below
MAX_ROUNDS = 40
RSS_GROWTH_MB = 150.0


class Camera:
    """Counts the frames a session's camera stream delivers (and drops them, so the test holds no video)."""

    def __init__(self, client):
        self.job = client.submit(api_name="/camera_stream")
        self.frames = 0
        self._stop = threading.Event()
        self._t = threading.Thread(target=self._drain, daemon=True)
        self._t.start()

    def _drain(self):
        while not self._stop.wait(0.25):
            self.take()

    def take(self):
        comm = self.job.communicator
        if comm is None:
            return
        with comm.lock:
            self.frames += len(comm.job.outputs)
            comm.job.outputs.clear()

    def close(self):
        self._stop.set()
        self._t.join()
        self.take()
        self.job.cancel()


def calls_in(message_html: str) -> list[str]:
    return [html.unescape(c) for c in re.findall(r"<li><code>(.*?)</code></li>", message_html)]


def last_assistant(history) -> str:
    for msg in reversed(history):
        if msg["role"] == "assistant" and not (msg.get("metadata") or {}).get("title"):
            content = msg["content"]
            return "".join(part.get("text", "") for part in content) if isinstance(content, list) else content
    return ""


def user_prompts(history) -> list[str]:
    out = []
    for msg in history:
        if msg["role"] == "user":
            content = msg["content"]
            out.append("".join(p.get("text", "") for p in content) if isinstance(content, list) else content)
    return out


def drive(url, name, obj, clock, warm, report):
    from gradio_client import Client

    client = Client(url, verbose=False)
    rec = {"turns": 0, "undos": 0, "problems": [], "frames": 0, "seconds": 0.0, "prompts": []}
    report[name] = rec
    try:
        client.predict(api_name="/on_load")
        cam = Camera(client)
        t0 = time.monotonic()
        prompt = f"Pick up the {obj.lower()}"
        for rnd in range(MAX_ROUNDS):
            history = client.predict(prompt, None, api_name="/on_submit")[0]
            rec["turns"] += 1
            rec["prompts"] = user_prompts(history)
            reply = last_assistant(history)
            if calls_in(reply) != [f"grasp_object(name='{obj}')"]:
                rec["problems"].append(f"round {rnd}: {reply[:300]}")
            status = client.predict(api_name="/handler_17")  # the Undo button
            if "Undone" not in status:
                rec["problems"].append(f"round {rnd}: undo said {status[:200]}")
            rec["undos"] += 1
            if rnd == 0:
                warm.wait(timeout=600)  # every session has its world before the memory baseline
            if time.monotonic() > clock["deadline"]:
                break
        rec["seconds"] = time.monotonic() - t0
        cam.close()
        rec["frames"] = cam.frames
    except Exception as e:  # noqa: BLE001 -- reported with the session's name, asserted by the test
        rec["problems"].append(f"{type(e).__name__}: {e}")
        warm.wait(0)


def test_four_sessions_no_cross_talk_bounded_memory(tmp_path, capsys):
    with ui_server(tmp_path, "--max-sessions", "6", env_extra={"MALLOC_ARENA_MAX": "2"}) as (url, proc):
        report: dict = {}
        warm = threading.Barrier(len(SESSIONS) + 1)
        warm_event = _BarrierEvent(warm)
        clock = {"deadline": float("inf")}  # the driving phase starts once every session is warm
        threads = [threading.Thread(target=drive, args=(url, n, o, clock, warm_event, report), daemon=True)
                   for n, o in SESSIONS.items()]
        for t in threads:
            t.start()
        warm_event.wait(timeout=600)
        clock["deadline"] = time.monotonic() + LOAD_SECONDS
        rss0 = rss_mb(proc.pid)
        peak = rss0
        while any(t.is_alive() for t in threads):
            peak = max(peak, rss_mb(proc.pid))
            time.sleep(1.0)
        for t in threads:
            t.join()
        rss1 = rss_mb(proc.pid)
    problems = {n: r["problems"] for n, r in report.items() if r["problems"]}
    assert not problems, problems
    for n, r in report.items():
        assert r["turns"] >= 2 and r["undos"] == r["turns"]
        own = f"Pick up the {SESSIONS[n].lower()}"
        assert r["prompts"] == [own] * r["turns"], (n, r["prompts"][:5])  # its own conversation only
    turns = sum(r["turns"] for r in report.values())
    fps = {n: r["frames"] / r["seconds"] for n, r in report.items() if r["seconds"]}
    with capsys.disabled():
        print(f"\nload: {len(report)} sessions, {turns} turns + {turns} undos in {LOAD_SECONDS:.0f} s, no cross-talk; "
              f"server RSS {rss0:.0f} MB after warm-up -> {rss1:.0f} MB at the end (peak {peak:.0f} MB, "
              f"growth {rss1 - rss0:+.0f} MB, bound {RSS_GROWTH_MB:.0f}); camera frames received per session: "
              + ", ".join(f"{n} {f:.1f} fps" for n, f in sorted(fps.items())))
    assert rss1 - rss0 <= RSS_GROWTH_MB, (rss0, rss1)
    assert all(r["frames"] > 0 for r in report.values()), "every session's camera delivered frames"


class _BarrierEvent:
    """One barrier the drivers and the test meet at once (a driver that failed passes it with wait(0))."""

    def __init__(self, barrier: threading.Barrier):
        self.barrier = barrier
        self.done = threading.Event()

    def wait(self, timeout=None):
        if self.done.is_set():
            return
        if timeout == 0:
            self.barrier.abort()
            self.done.set()
            return
        try:
            self.barrier.wait(timeout)
        except threading.BrokenBarrierError:
            pass
        self.done.set()
