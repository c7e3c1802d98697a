"""The study page end to end in a real headless Chromium (Debian's) against a real `skillcomposer ui --study`
server (real World, offline planner, real SQLite): one simulated participant enters an id, does the practice
task, one task in each condition (counterbalanced order) and both questionnaires (reloading the page once, which
resumes where they were), and reaches the thank-you;
then `skillcomposer study export` writes that participant's CSV, checked row by row, with SUS scores checked
against a hand calculation. The page must never show the condition names or the backend.
"""

from __future__ import annotations

import csv
import subprocess
import sys
import time

import pytest
from test_browser_ui import CHROMIUM_ARGS, VIEWPORT, WAIT_MS, browser, sync_api  # noqa: F401 -- fixtures
from ui_server import ROOT, ui_server

pytestmark = pytest.mark.browser

STUDY = """
name: browser-test
conditions:
- {name: alphacond, variant: coder}
- {name: betacond, variant: full}
practice: {scene: bananas, instruction: Practice by asking the robot to grab a banana.}
tasks:
- {id: peach, scene: feeding, instruction: Get the robot to put the peach on the plate., check: 24}
questionnaires:
  sus: true
  likert:
  - {id: easy, text: Getting the robot to do the task was easy.}
"""
# SUS answers per questionnaire, in page order (the participant's first condition, then the second).
FIRST = [4, 2, 5, 1, 4, 2, 5, 2, 4, 1]   # odd: 3+4+3+4+3 = 17, even: 3+4+3+3+4 = 17 -> 34 * 2.5 = 85.0
SECOND = [3, 3, 4, 2, 3, 3, 2, 4, 5, 3]  # odd: 2+3+2+1+4 = 12, even: 2+3+2+1+2 = 10 -> 22 * 2.5 = 55.0
HAND_SUS = (85.0, 55.0)


@pytest.fixture(scope="module")
def study_server(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("study")
    spec = tmp / "study.yaml"
    spec.write_text(STUDY, encoding="utf-8")
    with ui_server(tmp, "--study", str(spec), "--study-out", str(tmp / "records")) as (url, _proc):
        yield url, spec, tmp


def visible(page, selector: str) -> None:
    page.wait_for_selector(selector, state="visible", timeout=WAIT_MS)


def wait_text(page, selector: str, text: str) -> None:
    """Wait until the element exists (Gradio renders a hidden column's children only once shown) and says text."""
    page.wait_for_function("([sel, t]) => { const e = document.querySelector(sel); "
                           "return !!e && e.innerText.includes(t); }", arg=[selector, text], timeout=WAIT_MS)


def replies(page) -> int:
    return page.locator("#sc-chat .sc-summary, #sc-chat .sc-error").count()


def do_task(page, expect: str, prompt: str) -> None:
    visible(page, "#sc-study-task")
    wait_text(page, "#sc-study-instruction", expect)
    before = replies(page)
    page.fill("#sc-prompt textarea", prompt)
    page.click("#sc-send")
    deadline = time.monotonic() + WAIT_MS / 1000
    while replies(page) <= before:
        assert time.monotonic() < deadline, f"no reply to {prompt!r}: {page.inner_text('#sc-chat')[-1000:]}"
        page.wait_for_timeout(200)
    assert page.locator("#sc-chat .sc-summary").count() > before, page.inner_text("#sc-chat")[-1000:]
    page.click("#sc-study-done")


def answer(page, sus: list[int], easy: int) -> None:
    visible(page, "#sc-study-questionnaire")
    for i, a in enumerate(sus, start=1):
        page.locator(f"#sc-q-sus{i} label").nth(a - 1).click()
    page.locator("#sc-q-easy label").nth(easy - 1).click()
    page.click("#sc-study-submit")


def test_one_participant_through_the_study(study_server, browser):  # noqa: F811 -- the fixture
    url, spec, tmp = study_server
    ctx = browser.new_context(viewport=VIEWPORT)
    page = ctx.new_page()
    try:
        page.goto(url)
        visible(page, "#sc-study-welcome")
        page.fill("#sc-study-pid input, #sc-study-pid textarea", "Pete")
        page.click("#sc-study-start")
        wait_text(page, "#sc-study-status", "must end")  # a bad id is refused, nothing starts
        page.fill("#sc-study-pid input, #sc-study-pid textarea", "P01")
        page.click("#sc-study-start")

        do_task(page, "grab a banana", "Grab a banana")
        page.wait_for_function("() => (window.__scFrames || 0) > 0", timeout=WAIT_MS)  # the live camera runs
        page.locator("#sc-view label").nth(2).click()  # a preset view ("top") redraws the camera
        n = page.evaluate("window.__scFrames")
        page.wait_for_function(f"() => window.__scFrames > {n}", timeout=WAIT_MS)
        do_task(page, "peach on the plate", "Put the peach on the plate")
        # An incomplete questionnaire is refused with a message, then completed.
        visible(page, "#sc-study-questionnaire")
        page.click("#sc-study-submit")
        wait_text(page, "#sc-study-status", "no answer")
        answer(page, FIRST, 6)
        visible(page, "#sc-study-task")
        # A reloaded page asks for the id again and resumes at the first unfinished step (the second condition).
        page.reload()
        visible(page, "#sc-study-welcome")
        page.fill("#sc-study-pid input, #sc-study-pid textarea", "P01")
        page.click("#sc-study-start")
        wait_text(page, "#sc-study-header", "Part 2 of 2")
        do_task(page, "peach on the plate", "Put the peach on the plate")
        visible(page, "#sc-study-questionnaire")
        page.wait_for_timeout(500)
        assert page.locator("#sc-study-questionnaire input[type=radio]:checked").count() == 0  # starts blank
        answer(page, SECOND, 3)
        visible(page, "#sc-study-end")
        shown = page.inner_text("body")
        for secret in ("alphacond", "betacond", "offline planner", "variant"):
            assert secret not in shown
    finally:
        ctx.close()

    out = tmp / "export"
    proc = subprocess.run([sys.executable, "-m", "skillcomposer.cli", "study", "export", "--study", str(spec),
                           "--data", str(tmp / "records"), "--out", str(out)], cwd=ROOT, capture_output=True,
                          text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    with open(out / "participants" / "P01.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    # P01 takes the first row of the Latin square: the conditions in file order.
    got = [(r["position"], r["condition"], r["task"], r["scene"], r["ending"], r["success"], r["check_ok"],
            r["n_prompts"], r["prompts"]) for r in rows]
    assert got == [("1", "alphacond", "peach", "feeding", "done", "1", "1", "1", '["Put the peach on the plate"]'),
                   ("2", "betacond", "peach", "feeding", "done", "1", "1", "1", '["Put the peach on the plate"]')]
    assert [float(r["sus"]) for r in rows] == list(HAND_SUS)
    assert [r["easy"] for r in rows] == ["6.0", "3.0"]
    assert all(float(r["time_s"]) > 0 for r in rows)
    assert "Peach rests on Plate" in rows[0]["check_reason"]
    with open(out / "prompts.csv", newline="", encoding="utf-8") as fh:
        prompts = list(csv.DictReader(fh))
    assert [(p["task"], p["practice"], p["prompt"]) for p in prompts] == [
        ("practice", "1", "Grab a banana"), ("peach", "0", "Put the peach on the plate"),
        ("peach", "0", "Put the peach on the plate")]
    assert all(p["program"] for p in prompts)
    assert (out / "questionnaire.png").stat().st_size > 0
    libraries = sorted(p.name for p in (tmp / "records" / "libraries").iterdir() if p.suffix == ".db")
    assert libraries == ["P01--alphacond.db", "P01--betacond.db"]  # one per participant x condition
