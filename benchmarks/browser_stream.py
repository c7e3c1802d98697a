"""Where the CPU of the live camera goes while the arm moves: a real `skillcomposer ui` server, a real headless
Chromium (Debian's, through Playwright), one "Stack all the cubes" per configuration, and for the executing
stage: frames the page drew per second, the dropped rate, and CPU per drawn frame of the server's render thread
(update, draw, JPEG), llvmpipe's raster threads, the server's other threads (Gradio's event loop, the pacer
playing the taped run) and Chromium's processes (browser, renderer, GPU/compositor).

    MUJOCO_GL=egl .venv/bin/python benchmarks/browser_stream.py [--detail auto full reduced coarse fast] [--fps 30]

CPU from /proc (utime + stime per thread and process, 10 ms ticks); the load average is printed with every
figure. Prints figures only; nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))  # the tests' real-server helper: one way to start the page

from ui_server import ui_server

from skillcomposer.ui.app import CAMERA_FPS
from skillcomposer.ui.stream import dropped_frames

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--no-first-run"]
TICK = os.sysconf("SC_CLK_TCK")


def _stat(path: Path) -> tuple[str, int, float] | None:
    """(comm, ppid, cpu seconds) from a /proc stat file."""
    try:
        raw = path.read_text()
    except OSError:
        return None
    comm = raw[raw.index("(") + 1:raw.rindex(")")]
    f = raw[raw.rindex(")") + 2:].split()
    return comm, int(f[1]), (int(f[11]) + int(f[12])) / TICK


def _descendants(root: int) -> list[int]:
    parent = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit() and (st := _stat(d / "stat")) is not None:
            parent[int(d.name)] = st[1]
    out, todo = [], [root]
    while todo:
        p = todo.pop()
        kids = [c for c, pp in parent.items() if pp == p]
        out += kids
        todo += kids
    return out


def cpu_groups(server_pid: int) -> dict[str, float]:
    """CPU seconds so far: the server's threads by name, and every Chromium process by its --type."""
    groups: dict[str, float] = {}
    for task in (Path("/proc") / str(server_pid) / "task").iterdir():
        st = _stat(task / "stat")
        if st is None:
            continue
        name = ("server: render thread" if st[0] == "FrameStreamer" else
                "server: llvmpipe raster" if st[0].startswith("llvmpipe") else "server: other threads")
        groups[name] = groups.get(name, 0.0) + st[2]
    for pid in _descendants(os.getpid()):
        if pid == server_pid or pid in _descendants(server_pid):
            continue
        try:
            cmd = (Path("/proc") / str(pid) / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        line = b" ".join(cmd)
        if b"chromium" not in line:
            continue
        # Chromium rewrites its children's command lines into one string, so look for --type= anywhere.
        kind = line.split(b"--type=", 1)[1].split(b" ", 1)[0].decode() if b"--type=" in line else "browser"
        st = _stat(Path("/proc") / str(pid) / "stat")
        if st is not None:
            groups[f"chromium: {kind}"] = groups.get(f"chromium: {kind}", 0.0) + st[2]
    return groups


def run_once(page, server_pid: int, prompt: str) -> dict:
    page.fill("#sc-prompt textarea", prompt)
    before_replies = page.locator("#sc-chat .sc-summary, #sc-chat .sc-error").count()
    page.click("#sc-send")
    start = end = None
    cpu0 = cpu1 = None
    while page.locator("#sc-chat .sc-summary, #sc-chat .sc-error").count() <= before_replies:
        executing = "Working: executing" in page.inner_text("#sc-chat")
        if executing and start is None:
            start, cpu0 = page.evaluate("performance.now()"), cpu_groups(server_pid)
        if start is not None and end is None and not executing:
            end, cpu1 = page.evaluate("performance.now()"), cpu_groups(server_pid)
        page.wait_for_timeout(100)
    if start is not None and end is None:
        end, cpu1 = page.evaluate("performance.now()"), cpu_groups(server_pid)
    tags = [f for f in page.evaluate("window.__scFrameInfo") if start is not None and start <= f["t"] <= end]
    seconds = (end - start) / 1000 if start is not None else 0.0
    cpu = {k: cpu1.get(k, 0.0) - cpu0.get(k, 0.0) for k in cpu1} if cpu0 else {}
    return {"tags": tags, "seconds": seconds, "cpu": cpu}


def trace_summary(path: Path, top: int = 14) -> None:
    """The renderer's timeline events by total duration (nested events counted in each of their parents)."""
    import json

    events = json.loads(path.read_text())
    events = events["traceEvents"] if isinstance(events, dict) else events
    totals: dict[str, float] = {}
    for e in events:
        if e.get("ph") == "X" and "dur" in e:
            totals[e["name"]] = totals.get(e["name"], 0.0) + e["dur"] / 1000
    print("    trace (ms, all threads, nested events overlap):")
    for name, ms in sorted(totals.items(), key=lambda kv: -kv[1])[:top]:
        print(f"      {name:40s} {ms:8.0f}")


def report(label: str, r: dict) -> None:
    n, s = len(r["tags"]), r["seconds"]
    drops = dropped_frames(r["tags"]) if r["tags"] else {"dropped_rate": 0.0}
    details = "/".join(sorted({t["d"] for t in r["tags"]}))
    print(f"{label}: {n / s if s else 0:.1f} fps drawn over {s:.1f} s, dropped {drops['dropped_rate'] * 100:.1f}%, "
          f"detail {details}; load average {os.getloadavg()[0]:.1f}")
    total = sum(r["cpu"].values())
    for k, v in sorted(r["cpu"].items(), key=lambda kv: -kv[1]):
        print(f"    {k:28s} {v / s * 100:5.1f}% of a core, {v / max(n, 1) * 1000:5.1f} ms per drawn frame")
    print(f"    {'all':28s} {total / s * 100:5.1f}% of a core, {total / max(n, 1) * 1000:5.1f} ms per drawn frame")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--detail", nargs="+", default=["auto"], choices=("auto", "full", "reduced", "coarse", "fast"))
    ap.add_argument("--fps", type=float, default=CAMERA_FPS)
    ap.add_argument("--prompt", default="Stack all the cubes")
    ap.add_argument("--trace", action="store_true", help="also a Chromium timeline trace, summarised")
    ap.add_argument("--ways", nargs="+", default=["direct", "gradio"], choices=("direct", "gradio"),
                    help="direct: frames by the page's direct stream; gradio: that route blocked in the browser, "
                         "so frames come as data URIs in Gradio's messages (the way before)")
    ap.add_argument("--css", action="append", default=[], help="also measure with this CSS added to the page "
                    "(a candidate page change, tried beside the page as it is)")
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    print(f"{os.cpu_count()} CPUs; load average {os.getloadavg()[0]:.1f} at the start")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        for detail in args.detail:
            with tempfile.TemporaryDirectory() as tmp, \
                    ui_server(Path(tmp), "--camera-detail", detail, "--camera-fps", str(args.fps)) as (url, proc):
                for way in args.ways:  # one server, so both ways draw the same scene with the same renderer
                    measure(browser, url, proc.pid, args, detail, way)
                for css in args.css:
                    measure(browser, url, proc.pid, args, detail, "direct", css)
        browser.close()


def measure(browser, url: str, server_pid: int, args, detail: str, way: str, css: str = "") -> None:
    ctx = browser.new_context(viewport={"width": 1400, "height": 1050})
    if way == "gradio":
        ctx.route("**/sc-camera/**", lambda route: route.abort())
    page = ctx.new_page()
    page.goto(url)
    page.wait_for_function("() => (window.__scFrames || 0) > 0", timeout=240_000)
    if css:
        page.add_style_tag(content=css)
    time.sleep(2)
    if args.trace:
        browser.start_tracing(page=page, categories=["devtools.timeline", "blink", "cc", "gpu"])
    got = page.evaluate("window.__scStream") or "gradio"
    report(f"detail {detail}, frames by {got}{', with ' + css if css else ''}, target {args.fps:.0f} fps", run_once(page, server_pid, args.prompt))
    if args.trace:
        trace = Path(tempfile.gettempdir()) / f"browser_stream_trace_{detail}_{way}.json"
        trace.write_bytes(browser.stop_tracing())
        trace_summary(trace)
    ctx.close()


if __name__ == "__main__":
    main()
