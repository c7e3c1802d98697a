"""The web page end to end in a real headless Chromium (Debian's), driven by Playwright, against a real
`skillcomposer ui` server (real World, offline planner, SQLite library): stages appear, the camera moves while
the arm does, the reply lists the calls, a second similar prompt teaches a skill that shows in the library,
undo restores the scene, and two browser contexts have separate worlds. It also prints the frame rate the page
drew while the arm moved and saves docs/screenshot.png.
"""

from __future__ import annotations

import base64
import io
import os
import time
from pathlib import Path

import numpy as np
import pytest
from ui_server import ui_server

from skillcomposer.ui.stream import dropped_frames

pytestmark = pytest.mark.browser

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--no-first-run"]
ROOT = Path(__file__).resolve().parents[1]
SCREENSHOT = ROOT / "docs" / "screenshot.png"
WAIT_MS = 240_000  # generous waits for a loaded CI machine; nothing here asserts a speed
VIEWPORT = {"width": 1400, "height": 1050}


@pytest.fixture(scope="module")
def sync_api():
    if not CHROMIUM.exists():
        pytest.skip(f"Debian chromium is not installed at {CHROMIUM} (apt-get install -y chromium)")
    try:
        from playwright import sync_api
    except ImportError:
        pytest.skip("the playwright Python package is not installed (pip install playwright)")
    return sync_api


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    with ui_server(tmp_path_factory.mktemp("ui")) as (url, _proc):
        yield url


@pytest.fixture(scope="module")
def browser(sync_api):
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        yield b
        b.close()


# ---- page helpers


def open_page(browser, url):
    ctx = browser.new_context(viewport=VIEWPORT)
    page = ctx.new_page()
    page.goto(url)
    page.wait_for_function("() => (window.__scFrames || 0) > 0", timeout=WAIT_MS)
    return ctx, page


# The picture the camera shows, as the page decoded it: the canvas while the direct stream draws there, else the
# <img> that Gradio's data URIs go to.
DRAWN = """cam => { const c = cam.querySelector("canvas.sc-camcanvas"), img = cam.querySelector("img.sc-camimg");
  if (c && !c.hidden) return c.toDataURL("image/png");
  const d = document.createElement("canvas"); d.width = img.naturalWidth; d.height = img.naturalHeight;
  d.getContext("2d").drawImage(img, 0, 0); return d.toDataURL("image/png"); }"""
SHOWN = """cam => { const c = cam.querySelector("canvas.sc-camcanvas");
  return c && !c.hidden ? "canvas" : cam.querySelector("img.sc-camimg").src.slice(0, 60); }"""


def frame(page) -> np.ndarray:
    """The image the camera shows now, decoded."""
    from PIL import Image

    shown = page.eval_on_selector("#sc-camera .sc-cam", SHOWN)
    assert shown == "canvas" or shown.startswith("data:image/jpeg;base64,"), shown
    png = page.eval_on_selector("#sc-camera .sc-cam", DRAWN)
    image = Image.open(io.BytesIO(base64.b64decode(png.split(",", 1)[1])))
    assert image.size == (640, 480), image.size
    return np.asarray(image.convert("L"), dtype=float)


def changed(a: np.ndarray, b: np.ndarray, objects_only: bool = True) -> float:
    """Fraction of pixels that differ clearly (JPEG noise stays far below the threshold), in the part of the
    picture below the robot's resting pose, where the objects are: the streamer may switch the robot to its
    collision shapes mid-session (detail "auto"), which changes how the arm looks, not where things are."""
    rows = slice(int(a.shape[0] * 0.42), int(a.shape[0] * 0.92)) if objects_only else slice(None)
    return float(np.mean(np.abs(a[rows] - b[rows]) > 25))


def settled_frame(page, after: int | None = None) -> np.ndarray:
    """The camera image once the world is at rest: no new frame for 1.5 s (after frame number `after`, if given:
    the first frame showing an action's result can take a while on a loaded machine)."""
    if after is not None:
        page.wait_for_function(f"() => window.__scFrames > {after}", timeout=WAIT_MS)
    last = -1
    while True:
        n = page.evaluate("window.__scFrames")
        if n == last:
            return frame(page)
        last = n
        page.wait_for_timeout(1500)


def chat_text(page) -> str:
    return page.inner_text("#sc-chat")


def page_messages(page) -> str:
    return " ".join(page.locator("#sc-chat .message").all_inner_texts())


def send(page, text: str) -> None:
    page.fill("#sc-prompt textarea", text)
    page.click("#sc-send")


def replies(page) -> int:
    return page.locator("#sc-chat .sc-summary, #sc-chat .sc-error").count()


def run_prompt(page, text: str) -> dict:
    """Send a prompt and follow it: the stage titles seen, and the frames drawn while it was executing."""
    before = replies(page)
    send(page, text)
    stages, exec_start, exec_end = set(), None, None
    deadline = time.monotonic() + WAIT_MS / 1000
    while replies(page) <= before:
        assert time.monotonic() < deadline, f"no reply to {text!r}; chat says:\n{chat_text(page)[-1500:]}"
        now = page.evaluate("performance.now()")
        t = chat_text(page)
        for stage in ("writing the program", "evaluating", "validating", "dry run", "executing", "learning"):
            if stage in t:
                stages.add(stage)
        working_exec = "Working: executing" in t
        if working_exec and exec_start is None:
            exec_start = now
        if exec_start is not None and exec_end is None and not working_exec:
            exec_end = now
        page.wait_for_timeout(100)
    if exec_start is not None and exec_end is None:
        exec_end = page.evaluate("performance.now()")
    times = page.evaluate("window.__scFrameTimes")
    drawn = [x for x in times if exec_start is not None and exec_start <= x <= exec_end]
    tags = [f for f in page.evaluate("window.__scFrameInfo")
            if exec_start is not None and exec_start <= f["t"] <= exec_end]
    return {"stages": stages, "frames": len(drawn), "seconds": ((exec_end - exec_start) / 1000.0
                                                                   if exec_start is not None else 0.0),
            "tags": tags}


# ---- the tests


def test_stack_learn_undo_and_frame_rate(server, browser, capsys):
    ctx, page = open_page(browser, server)
    try:
        assert "offline planner" in page.inner_text("#sc-banner")
        start = settled_frame(page)

        first = run_prompt(page, "Stack all the cubes")
        assert {"writing the program", "executing"} <= first["stages"], first
        reply = page.locator("#sc-chat .sc-calls").last
        calls = reply.locator("li").all_inner_texts()
        assert any("grasp_object" in c for c in calls), calls
        assert first["frames"] >= 10, f"the camera barely changed while the arm moved: {first}"
        fps = first["frames"] / first["seconds"]
        cores = os.cpu_count()
        # Every drawn frame carries the renderer's tag, which the page read back (not a speed: a behaviour).
        assert len(first["tags"]) == first["frames"], "the page could not read the frame tags"
        assert page.evaluate("window.__scStream") == "direct", "the frames did not come by the direct stream"
        drops = dropped_frames(first["tags"])
        details = sorted({t["d"] for t in first["tags"]})
        with capsys.disabled():  # the figures belong in the test log even without -s
            print(f"\nbrowser drew {fps:.1f} fps at 640x480 while the arm moved ({first['frames']} frames in "
                  f"{first['seconds']:.1f} s; {cores} CPU cores, load average {os.getloadavg()[0]:.1f}); "
                  f"dropped {drops['dropped_rate'] * 100:.1f}% ({drops['not_drawn']} rendered but not drawn, "
                  f"{drops['not_rendered']} ticks not rendered, of {drops['rendered'] + drops['not_rendered']}); "
                  f"detail {'/'.join(details)}")
        stacked = settled_frame(page)
        assert changed(start, stacked) > 0.003, "the picture did not change after stacking"

        n = page.evaluate("window.__scFrames")
        page.click("#sc-undo")
        page.wait_for_function("() => document.querySelector('#sc-manual-status').innerText.includes('Undone')",
                               timeout=WAIT_MS)
        undone = settled_frame(page, after=n)
        assert changed(start, undone) < 0.25 * changed(start, stacked), "undo did not restore the scene"

        second = run_prompt(page, "Stack all the cubes again")
        assert "executing" in second["stages"], second
        page.wait_for_selector("#sc-library .sc-skillcard", timeout=WAIT_MS)
        assert "New skill learned" in chat_text(page)
        card = page.locator("#sc-library .sc-skillcard").first
        assert "used" in card.inner_text()
        SCREENSHOT.parent.mkdir(exist_ok=True)
        page.screenshot(path=str(SCREENSHOT), full_page=True)
        edit_skill(page)
    finally:
        ctx.close()
    ctx, page = open_page(browser, server)  # a new tab reads the shared library from the database
    try:
        page.wait_for_selector('#sc-library .sc-skillcard[data-skill="stack_them"]', timeout=WAIT_MS)
    finally:
        ctx.close()


def edit_skill(page) -> None:
    """Rename the first skill to stack_them and give it a description with markup in it."""
    page.fill("#sc-newname textarea, #sc-newname input", "stack_them")
    page.click("#sc-rename")
    page.wait_for_selector('#sc-library .sc-skillcard[data-skill="stack_them"]', timeout=WAIT_MS)
    # Picking the renamed skill refills the description box; type only after that round trip.
    current = page.inner_text('#sc-library .sc-skillcard[data-skill="stack_them"] .sc-skilldesc')
    page.wait_for_function("(t) => document.querySelector('#sc-desc textarea').value === t", arg=current,
                           timeout=WAIT_MS)
    page.fill("#sc-desc textarea", "Stack <b>the</b> cubes.")
    page.click("#sc-save-desc")
    page.wait_for_function("() => document.querySelector('#sc-lib-status').innerText.includes('saved')",
                           timeout=WAIT_MS)
    desc = page.locator('#sc-library .sc-skillcard[data-skill="stack_them"] .sc-skilldesc')
    assert desc.inner_text() == "Stack <b>the</b> cubes.", desc.inner_html()  # shown as text, not markup


def test_two_browser_contexts_have_separate_worlds(server, browser):
    ctx_a, a = open_page(browser, server)
    ctx_b, b = open_page(browser, server)
    try:
        a0, b0 = settled_frame(a), settled_frame(b)
        run_prompt(a, "Stack all the cubes")
        a1, b1 = settled_frame(a), settled_frame(b)
        assert changed(a0, a1) > 0.003
        assert changed(b0, b1) < 0.25 * changed(a0, a1), "tab B's world moved with tab A's program"
        assert replies(b) == 0 and "Stack all the cubes" not in page_messages(b), "tab B sees tab A's chat"
        frames_a = a.evaluate("window.__scFrames")
        b.get_by_label("10 cm").check()
        n = b.evaluate("window.__scFrames")
        b.get_by_role("button", name="x −", exact=True).click()
        b.wait_for_function("() => document.querySelector('#sc-manual-status').innerText.includes('jog')",
                            timeout=WAIT_MS)
        status = b.inner_text("#sc-manual-status")
        assert "done" in status, status
        b2 = settled_frame(b, after=n)
        assert changed(b1, b2, objects_only=False) > 0.0003, "jogging did not move tab B's arm"
        n = b.evaluate("window.__scFrames")
        b.click("#sc-scene input")
        b.get_by_role("option", name="feeding").click()
        b.wait_for_function("() => document.querySelector('#sc-manual-status').innerText.includes('feeding')",
                            timeout=WAIT_MS)
        b3 = settled_frame(b, after=n)
        assert changed(b2, b3, objects_only=False) > 0.02, "choosing the feeding scene did not change tab B's view"
        assert a.evaluate("window.__scFrames") == frames_a, "tab B's jog and scene change redrew tab A's camera"
    finally:
        ctx_a.close()
        ctx_b.close()
