"""The viewer end to end in headless Chromium (Debian's ``chromium``, driven by Playwright).

Skipped with the reason where chromium or playwright is missing, unless ``CI`` is set
(then missing tools fail). Screenshots go to ``tmp/artefacts/`` (gitignored).
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

import pytest

from tests._server import ROOT

pytestmark = pytest.mark.http

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARTEFACTS = ROOT / "tmp" / "artefacts"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]

try:
    from playwright.sync_api import Page, sync_playwright
except ImportError:  # pragma: no cover - depends on the machine
    sync_playwright = None


def _missing() -> str | None:
    if sync_playwright is None:
        return "playwright for Python is not installed"
    if not Path(CHROMIUM).exists():
        return "Debian's chromium is not installed (apt-get install chromium)"
    return None


@pytest.fixture(scope="module")
def browser_page(live_server: str) -> Iterator[tuple[Any, list[str], list[str]]]:
    reason = _missing()
    if reason:
        if os.environ.get("CI"):
            pytest.fail(f"CI is set but {reason}")
        pytest.skip(reason)
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    errors: list[str] = []
    hosts: list[str] = []
    assert sync_playwright is not None
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        page.on("request", lambda r: hosts.append(urlparse(r.url).hostname or r.url))
        yield page, errors, hosts
        browser.close()


def _local_only(hosts: list[str]) -> None:
    outside = {h for h in hosts if h not in ("127.0.0.1",) and not h.startswith(("data:", "blob:"))}
    assert not outside, f"requests left 127.0.0.1: {outside}"


def _send_example(page: Page, name: str) -> None:
    label = page.locator("#example option", has_text=name).first.text_content()
    assert label is not None
    page.select_option("#example", label=label)
    page.click("#send")
    page.wait_for_selector("body[data-state=shown]", timeout=60_000)
    loaded = "[...document.querySelectorAll('#plots img')].every(i => i.naturalWidth > 0)"
    page.wait_for_function(f"() => {loaded}", timeout=60_000)


def _canvas_drawn(page: Page) -> bool:
    return bool(
        page.evaluate(
            """() => { const c = document.getElementById('scene');
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            for (let i = 3; i < d.length; i += 4) if (d[i] > 0) return true; return false; }"""
        )
    )


def test_viewer_loads_runs_a_trajectory_and_animates(browser_page: Any, live_server: str) -> None:
    page, errors, hosts = browser_page
    page.goto(f"{live_server}/viewer")
    page.wait_for_function("() => document.querySelectorAll('#example option').length > 5")
    _send_example(page, "/v1/trajectories/cartesian — planar_2r_segments")
    assert page.locator("#plots img").count() >= 2  # trajectory and arm
    assert page.locator("#certificate tbody tr").count() > 3
    assert "ok" in (page.text_content("#verdict") or "")
    assert _canvas_drawn(page)
    before = page.evaluate("() => document.getElementById('scene').toDataURL()")
    page.fill("#time", "700")
    page.dispatch_event("#time", "input")
    after = page.evaluate("() => document.getElementById('scene').toDataURL()")
    assert before != after, "moving the time slider moves the arm"
    assert "Planar arm" in (page.text_content("#scene-note") or "")
    page.screenshot(path=str(ARTEFACTS / "viewer-arm.png"), full_page=True)
    assert not errors, errors
    _local_only(hosts)


def test_viewer_plan_path_problem_and_stored_list(browser_page: Any, live_server: str) -> None:
    page, errors, hosts = browser_page
    page.goto(f"{live_server}/viewer")
    page.wait_for_function("() => document.querySelectorAll('#example option').length > 5")
    page.check("#store")
    _send_example(page, "/v1/plans — triangulation_no_smoothing")
    assert page.locator("#plots img").count() == 2  # path and trajectory
    page.click("#play")
    page.wait_for_timeout(400)
    assert _canvas_drawn(page)
    page.screenshot(path=str(ARTEFACTS / "viewer-plan.png"), full_page=True)
    page.wait_for_selector("#trajectories li a")
    page.evaluate("() => { document.body.dataset.state = 'opening'; }")
    page.click("#trajectories li a >> nth=0")
    page.wait_for_selector("body[data-state=shown]")
    assert (page.text_content("#status") or "").startswith("stored trajectory")
    page.uncheck("#store")
    page.fill("#endpoint", "/v1/trajectories")
    page.fill("#body", '{"method": "cubic", "waypoints": [[0], [1]], "times": [1, 0]}')
    page.click("#send")
    page.wait_for_selector("#problem:not([hidden])")
    text = page.text_content("#problem") or ""
    assert "422" in text and "times" in text
    page.screenshot(path=str(ARTEFACTS / "viewer-problem.png"), full_page=True)
    assert not [e for e in errors if "422" not in e], errors  # the 422 itself is logged
    _local_only(hosts)


def test_docs_pages_render_offline(browser_page: Any, live_server: str) -> None:
    page, errors, hosts = browser_page
    errors.clear()
    page.goto(f"{live_server}/docs")
    page.wait_for_selector(".opblock", timeout=30_000)
    page.screenshot(path=str(ARTEFACTS / "docs.png"))
    page.goto(f"{live_server}/redoc")
    page.wait_for_selector("h1", timeout=30_000)
    page.screenshot(path=str(ARTEFACTS / "redoc.png"))
    assert not errors, errors
    _local_only(hosts)


def _slider_moves_the_picture(page: Page) -> None:
    page.fill("#time", "0")
    page.dispatch_event("#time", "input")
    before = page.evaluate("() => document.getElementById('scene').toDataURL()")
    page.fill("#time", "1000")
    page.dispatch_event("#time", "input")
    after = page.evaluate("() => document.getElementById('scene').toDataURL()")
    assert before != after, "moving the time slider moves the picture"


@pytest.mark.parametrize(
    ("example", "robot"),
    [
        ("/v1/trajectories/cartesian — ur5e_line", "ur5e: 11 collision shapes"),
        ("/v1/trajectories/cartesian — puma560_line", "puma560: joint frames"),
        ("/v1/plans/arm — panda_over_a_table", "panda: 59 collision shapes"),
    ],
)
def test_viewer_draws_3d_arms_from_their_collision_shapes(
    browser_page: Any, live_server: str, example: str, robot: str
) -> None:
    page, errors, hosts = browser_page
    errors.clear()
    page.goto(f"{live_server}/viewer")
    page.wait_for_function("() => document.querySelectorAll('#example option').length > 5")
    with page.expect_response(lambda r: r.url.endswith("/v1/robots/fk")) as fk:
        _send_example(page, example)
    assert fk.value.status == 200
    note = page.text_content("#scene-note") or ""
    assert robot in note and "orthographic" in note, note
    assert _canvas_drawn(page)
    assert page.locator("#plots img").count() >= 2  # trajectory and arm
    _slider_moves_the_picture(page)
    # dragging turns the view
    before = page.evaluate("() => document.getElementById('scene').toDataURL()")
    box = page.locator("#scene").bounding_box()
    assert box is not None
    page.mouse.move(box["x"] + 200, box["y"] + 200)
    page.mouse.down()
    page.mouse.move(box["x"] + 260, box["y"] + 220, steps=4)
    page.mouse.up()
    assert page.evaluate("() => document.getElementById('scene').toDataURL()") != before
    name = example.rsplit("— ", 1)[1]
    page.screenshot(path=str(ARTEFACTS / f"viewer-3d-{name}.png"), full_page=True)
    assert not errors, errors
    _local_only(hosts)


def test_viewer_steps_through_scene_check_configurations(
    browser_page: Any, live_server: str
) -> None:
    page, errors, hosts = browser_page
    errors.clear()
    page.goto(f"{live_server}/viewer")
    page.wait_for_function("() => document.querySelectorAll('#example option').length > 5")
    _send_example(page, "/v1/scenes/check — panda_configurations")
    note = page.text_content("#scene-note") or ""
    assert "1 scene objects" not in note and "2 scene objects" in note, note
    assert "configuration" in (page.text_content("#clock") or "")
    assert _canvas_drawn(page)
    _slider_moves_the_picture(page)
    page.screenshot(path=str(ARTEFACTS / "viewer-3d-scene-check.png"), full_page=True)
    assert not errors, errors
    _local_only(hosts)


@pytest.mark.parametrize(
    ("example", "words"),
    [
        ("/v1/navigation/simulate — dstar_lite_rays", ["Simulation (dstar_lite", "rays sensor"]),
        ("/v1/navigation — partly_known_disc_robot", ["Navigation session", "known"]),
    ],
)
def test_viewer_shows_navigation_answers(
    browser_page: Any, live_server: str, example: str, words: list[str]
) -> None:
    page, errors, hosts = browser_page
    errors.clear()
    page.goto(f"{live_server}/viewer")
    page.wait_for_function("() => document.querySelectorAll('#example option').length > 5")
    _send_example(page, example)
    note = page.text_content("#scene-note") or ""
    assert all(w in note for w in words), note
    assert _canvas_drawn(page)
    _slider_moves_the_picture(page)
    name = example.rsplit("— ", 1)[1]
    page.screenshot(path=str(ARTEFACTS / f"viewer-navigation-{name}.png"), full_page=True)
    assert not errors, errors
    _local_only(hosts)


def test_viewer_draws_grown_obstacles_of_a_turning_rod(browser_page: Any, live_server: str) -> None:
    page, errors, hosts = browser_page
    errors.clear()
    page.goto(f"{live_server}/viewer")
    page.wait_for_function("() => document.querySelectorAll('#example option').length > 5")
    _send_example(page, "/v1/plans — grid_turning_rod")
    assert "C-space obstacles at the robot's heading now" in (
        page.text_content("#scene-note") or ""
    )
    grown = """() => { const c = document.getElementById('scene'), d = c.getContext('2d')
        .getImageData(0, 0, c.width, c.height).data; let n = 0;
        for (let i = 0; i < d.length; i += 4)
          if (d[i] === 246 && d[i + 1] === 215 && d[i + 2] === 176) n++;
        return n; }"""
    assert page.evaluate(grown) > 100, "the light orange C-space obstacles are on the canvas"
    _slider_moves_the_picture(page)
    page.screenshot(path=str(ARTEFACTS / "viewer-grown-rod.png"), full_page=True)
    assert not errors, errors
    _local_only(hosts)
