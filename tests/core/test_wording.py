"""The plain event lines families read (yolo_robot.wording): short, in the page's words,
never a list of numbers, and nothing for the log's noise."""

from __future__ import annotations

from typing import Any

import pytest

from yolo_robot import find_character, simulate
from yolo_robot.wording import MAX_WORDS, share_words, words


def test_every_record_of_a_real_session_is_a_short_line_or_nothing() -> None:
    ran = simulate(find_character("sunny"), "football", seed=4)
    records = ran.session.log.records
    said = [(r, words(r)) for r in records]
    assert any(r["type"] == "path" for r in records)
    for r, line in said:
        if r["type"] in ("path", "behavior_end"):
            assert line is None, r
        if line is not None:
            assert len(line) <= MAX_WORDS
            assert "[" not in line and "=" not in line and "_" not in line, line
    lines = [line for _, line in said if line]
    assert "You picked YOLO up" in lines and "YOLO says hello" in lines
    assert any(line.startswith("YOLO mirrored your ") for line in lines)
    assert lines[-1] == "The session ended: the story is finished"


@pytest.mark.parametrize(
    ("record", "line"),
    [
        (
            {
                "type": "shape",
                "shape": "spikes",
                "confidence": 0.9,
                "window": "gesture",
                "window_start": 1.0,
                "window_end": 4.2,
            },
            "You drew a zig-zag (3.2 s)",
        ),
        (
            {
                "type": "shape",
                "shape": "none",
                "confidence": 0.0,
                "window": "gesture",
                "reason": "too_short",
                "window_start": 1.0,
                "window_end": 1.2,
            },
            "YOLO saw no shape: the movement was too short",
        ),
        (
            {
                "type": "shape",
                "shape": "rect",
                "confidence": 0.7,
                "window": "held",
                "provisional": True,
            },
            None,
        ),
        (
            {
                "type": "behavior_start",
                "role": "creativity",
                "technique": "mirror",
                "shape": "spikes",
                "answered_with": "spikes",
            },
            "YOLO mirrored your zig-zag",
        ),
        (
            {
                "type": "behavior_start",
                "role": "creativity",
                "technique": "contrast",
                "shape": "circle",
                "answered_with": "curved",
            },
            "YOLO answered your circle with a wave: a surprise (contrast)",
        ),
        (
            {
                "type": "behavior_start",
                "role": "social",
                "index": 1,
                "reason": "chance",
                "drawn": "rect",
                "creative_share": 0.5,
            },
            "This time YOLO answered with a friendly move: it answers with your shape about "
            "half the time",
        ),
        (
            {
                "type": "behavior_start",
                "role": "social",
                "index": 0,
                "reason": "no_answer",
                "drawn": "circle",
                "creative_share": 0.5,
            },
            "YOLO answered your circle with a friendly move: it has no shape answer for it in "
            "this part of the story",
        ),
        (
            {
                "type": "behavior_start",
                "role": "social",
                "index": 0,
                "reason": "no_shape",
                "drawn": "none",
                "creative_share": 0.8,
            },
            "YOLO answered your touch with a friendly move (it saw no clear shape)",
        ),
        (
            {"type": "behavior_start", "role": "social", "index": 0},
            "YOLO answered your touch with a friendly move",
        ),
        ({"type": "behavior_start", "role": "attention"}, "YOLO calls you to come and play"),
        ({"type": "behavior_start", "role": "puppeteer"}, None),
        ({"type": "touch_end", "duration": 3.24}, "You let go of YOLO after 3.2 s"),
        ({"type": "phase", "phase": "climax"}, "The story reaches its climax"),
        (
            {"type": "session_end", "reason": "panel_stop"},
            "The session ended: stopped from the panel",
        ),
        ({"type": "session_end", "reason": "watchdog_fault"}, "The session ended: watchdog fault"),
        (
            {"type": "error", "where": "recognizer", "message": "boom"},
            "Something went wrong in the shape recogniser; YOLO goes on (see the log)",
        ),
        ({"type": "path", "source": "touch", "dx": [1, 2], "dy": [3, 4]}, None),
        ({"type": "session_start", "character": "Bad\x1b[2J"}, "A new session with Bad\\x1b[2J"),
    ],
)
def test_lines(record: dict[str, Any], line: str | None) -> None:
    assert words({"t": 1.0, **record}) == line


def test_a_long_name_is_cut_to_the_limit() -> None:
    line = words({"t": 0.0, "type": "session_start", "character": "x" * 500})
    assert line is not None and len(line) == MAX_WORDS and line.endswith("…")


@pytest.mark.parametrize(
    ("share", "said"),
    [
        (0.5, "about half the time"),
        (0.9, "nine times in ten"),
        (0.8, "four times in five"),
        (0.75, "three times in four"),
        (0.2, "one time in five"),
        (0.1, "one time in ten"),
        (1 / 3, "one time in three"),
        (0.05, "about 5 % of the time"),
        (0.95, "about 95 % of the time"),
        (0.999, "about 100 % of the time"),
        (0.0, "never"),
        (1.0, "every time"),
    ],
)
def test_share_words(share: float, said: str) -> None:
    assert share_words(share) == said


def test_every_declared_event_type_has_words_or_is_silent() -> None:
    """A new event type must be given a family's line or be declared noise (wording.SILENT)."""
    from yolo_robot.events import EVENTS
    from yolo_robot.wording import _LINES, SILENT

    assert set(_LINES).isdisjoint(SILENT)
    assert set(_LINES) | SILENT == set(EVENTS)


def test_every_end_reason_but_a_code_stop_has_words() -> None:
    from yolo_robot.events import EndReason
    from yolo_robot.wording import END_WORDS

    assert set(EndReason) - set(END_WORDS) == {EndReason.STOP, EndReason.ERROR}
    assert words({"type": "session_end", "reason": EndReason.HUB_STOP}) == (
        "The session ended: stopped from the classroom panel"
    )
