"""The original example programs, re-written in the original's style, run to the end of
their story in virtual time, log what spec §6–7 says, and equal the shipped characters."""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from tests.compat.compat_support import EXAMPLES, LONG_STORY, Ran
from yolo_robot.characters import find_character
from yolo_robot.characters.serialize import character_data, same_character

RED = [1.0, 0.0, 0.0]
WHITE = [1.0, 1.0, 1.0]
BLACK = [0.0, 0.0, 0.0]

#: script → (shipped character it describes, minutes of its three phases)
STORIES: dict[str, tuple[str | None, tuple[float, float, float]]] = {
    "hello_world": ("hello-world", (5.0, 5.0, 5.0)),
    "mickey": ("mickey", (3.1, 5.1, 3.1)),
    "barbie": ("barbie", (3.1, 5.1, 3.1)),
    "bugs_bunny": ("bugs-bunny", (3.1, 5.1, 3.1)),
    "genie": ("genie", (5.1, 5.1, 5.1)),
    "exuberant": ("exuberant", (2.0, 5.0, 2.0)),
    "harmonious": ("harmonious", (2.0, 5.0, 2.0)),
    "aloof": ("aloof", (2.0, 5.0, 2.0)),
    "neutral": (None, (2.0, 5.0, 2.0)),
    "without_profiles": (None, (5.0, 5.0, 5.0)),
}


def blinks(record: dict[str, Any]) -> list[dict[str, Any]]:
    return [p for p in record["parts"] if "blink" in p]


def moves(record: dict[str, Any]) -> list[dict[str, Any]]:
    return [p for p in record["parts"] if "move" in p]


def rgb(hex_colour: str) -> list[float]:
    return [round(int(hex_colour[i : i + 2], 16) / 255, 2) for i in (1, 3, 5)]


@pytest.mark.parametrize("script", sorted(STORIES))
def test_runs_to_the_end_of_its_story(script: str, run_example: Callable[..., Ran]) -> None:
    ran = run_example(script)
    _, minutes = STORIES[script]
    end = ran.of("session_end")[0]
    assert end["reason"] == "story_end"
    assert ran.agent.result.reason == "story_end"
    # phases at the minutes of the script, measured from the first release
    start = ran.story_start
    climax = ran.of("phase", phase="climax")[0]["t"]
    falling = ran.of("phase", phase="falling_action")[0]["t"]
    story_end = ran.of("story_end")[0]["t"]
    tick = 1 / 50
    assert climax - start == pytest.approx(60 * minutes[0], abs=tick)
    assert falling - start == pytest.approx(60 * (minutes[0] + minutes[1]), abs=tick)
    assert story_end - start == pytest.approx(60 * sum(minutes), abs=tick)
    # the goodbye ends the story, then lights off and wheels stopped
    world = ran.agent.world
    assert world.lights_log[-1][1].is_off
    assert world.command.is_stopped
    # the hello plays fully before any response (a defect of the original, fixed)
    hello_id = ran.of("behavior_start", role="hello")[0]["id"]
    hello_end = ran.of("behavior_end", id=hello_id)
    responses = [r for r in ran.of("behavior_start") if r["role"] in ("social", "creativity")]
    if hello_end and responses:
        assert hello_end[0]["outcome"] == "completed"
        assert responses[0]["t"] >= hello_end[0]["t"]


@pytest.mark.parametrize("script", [s for s, (name, _) in STORIES.items() if name])
def test_equals_the_shipped_character(script: str, run_example: Callable[..., Ran]) -> None:
    ran = run_example(script)
    shipped = find_character(STORIES[script][0] or "")
    played = ran.agent.session.character
    assert character_data(played) == character_data(shipped)
    assert same_character(played, shipped)


def test_mickey_logs_what_the_spec_says(run_example: Callable[..., Ran]) -> None:
    ran = run_example("mickey", scenario=LONG_STORY)
    (hello,) = ran.of("behavior_start", role="hello")
    (blink,) = blinks(hello)
    assert blink["blink"] == "ease_in" and rgb(blink["color"]) == RED
    assert (blink["brightness"], blink["repetitions"], blink["seconds"]) == (255, 3, 2.0)
    creative = ran.of("behavior_start", role="creativity")
    assert len(creative) >= 5
    for r in creative:
        (move,) = moves(r)
        assert (move["move"], move["speed"], move["repetitions"], move["seconds"]) == (
            "loops",
            30,
            2,
            1.5,
        )
        assert blinks(r)[0]["blink"] == "ease_in_out"
    techniques = {r["phase"]: r["technique"] for r in creative}
    assert techniques.get("rising_action") == "mirror"
    assert techniques.get("climax") == "contrast"
    assert techniques.get("falling_action") == "mirror"
    socials = ran.of("behavior_start", role="social")
    assert socials, "a social response happens in a seeded football story"
    for r in socials:
        assert [m["move"] for m in moves(r)] in (["circle"], [])
    puppeteer = ran.of("behavior_start", role="puppeteer")
    assert blinks(puppeteer[0])[0]["repetitions"] == 0  # held: red until released


def test_hello_world_says_hello_and_nothing_else(run_example: Callable[..., Ran]) -> None:
    ran = run_example("hello_world")
    (hello,) = ran.of("behavior_start", role="hello")
    (blink,) = blinks(hello)
    assert blink["blink"] == "ease_in_out" and blink["brightness"] == 120
    assert rgb(blink["end_color"]) == WHITE
    assert not ran.of("behavior_start", role="social")
    assert not ran.of("behavior_start", role="creativity")
    assert not ran.of("behavior_start", role="idle")


def test_bugs_bunny_calls_every_ten_seconds(run_example: Callable[..., Ran]) -> None:
    ran = run_example("bugs_bunny", scenario=LONG_STORY)
    calls = [r["t"] for r in ran.of("behavior_start", role="attention")]
    assert len(calls) > 10
    assert all(b - a >= 10.0 - 1e-6 for a, b in itertools.pairwise(calls))
    phases = {r["phase"]: moves(r)[0]["move"] for r in ran.of("behavior_start", role="creativity")}
    assert phases == {"rising_action": "circle", "climax": "spikes", "falling_action": "circle"}


def test_genie_speeds_are_clipped_to_90(run_example: Callable[..., Ran]) -> None:
    ran = run_example("genie", scenario=LONG_STORY)
    driven = [m for r in ran.of("behavior_start") for m in moves(r)]
    assert driven and all(m["move"] == "circle" and m["speed"] == 90 for m in driven)


def test_exuberant_preset_is_slow_mirror_then_fast_contrast(
    run_example: Callable[..., Ran],
) -> None:
    ran = run_example("exuberant", seed=2)
    creative = ran.of("behavior_start", role="creativity")
    by_phase: dict[str, set[float]] = {}
    for r in creative:
        by_phase.setdefault(r["phase"], set()).add(moves(r)[0]["speed"])
        assert r["technique"] == ("contrast" if r["phase"] == "climax" else "mirror")
    assert by_phase.get("rising_action") == {30}
    assert by_phase.get("climax") == {90}


def test_aloof_preset_parses_and_runs(run_example: Callable[..., Ran]) -> None:
    # In the original this preset did not even parse (spec §6, a stray parenthesis).
    ran = run_example("aloof")
    assert not ran.of("behavior_start", role="attention")
    for r in ran.of("behavior_start", role="social"):
        for m in moves(r):
            assert (m["move"], m["speed"]) == ("straight", 20)


def test_a_script_runs_from_the_shell(tmp_path: Path) -> None:
    log = tmp_path / "mickey.jsonl"
    env = {
        **os.environ,
        "YOLO_ROBOT_BODY": "sim",
        "YOLO_ROBOT_CLOCK": "virtual",
        "YOLO_ROBOT_SCENARIO": "football",
        "YOLO_ROBOT_SEED": "7",
        "YOLO_ROBOT_LOG": str(log),
    }
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / "mickey.py")],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "session ended (story_end)" in done.stdout
    assert "phase climax" in done.stdout  # events are printed as they happen
    assert log.read_text(encoding="utf-8").count('"type":"behavior_start"') > 10


def test_every_example_is_tested() -> None:
    assert {p.stem for p in EXAMPLES.glob("*.py")} == set(STORIES)


def test_ctrl_c_ends_a_real_time_script_cleanly(tmp_path: Path) -> None:
    log = tmp_path / "interrupted.jsonl"
    env = {
        **os.environ,
        "YOLO_ROBOT_BODY": "sim",
        "YOLO_ROBOT_CLOCK": "real",
        "YOLO_ROBOT_SEED": "1",
        "YOLO_ROBOT_LOG": str(log),
    }
    proc = subprocess.Popen(
        [sys.executable, str(EXAMPLES / "mickey.py")],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 60
        while '"type":"touch_start"' not in (log.read_text() if log.exists() else ""):
            assert time.monotonic() < deadline and proc.poll() is None
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0
    assert "Current interaction finished due to user input!" in out
    records = [json.loads(line) for line in log.read_text().splitlines()]
    assert records[-1]["type"] == "session_end" and records[-1]["reason"] == "sigint"
