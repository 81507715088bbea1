"""Gesture recognition (the default): the answer is the whole touch's shape, or none."""

from __future__ import annotations

from collections.abc import Sequence

import pytest

from yolo_robot.characters import load_character_text
from yolo_robot.errors import CharacterError
from yolo_robot.planner import GestureLimits
from yolo_robot.shapes.base import FixedRecognizer, Point, Recognition
from yolo_robot.vocab import Shape

from ..conftest import play
from .test_planner import make_tester


def drag(at: float, points: str, seconds: float, release: float) -> str:
    return (
        f'[[actions]]\nat = {at}\ndo = "hold"\n'
        f'[[actions]]\nat = {at + 0.1}\ndo = "drag"\npoints = {points}\nseconds = {seconds}\n'
        f'[[actions]]\nat = {release}\ndo = "release"\n'
    )


ZIGZAG = "[[0, 0], [300, 400], [600, 0], [900, 400], [1200, 0]]"
TINY = "[[0, 0], [30, 45], [60, 0], [90, 45]]"


class Recording:
    """Answers spikes with a given confidence, and remembers every path it was given."""

    def __init__(self, confidence: float = 0.9) -> None:
        self.confidence = confidence
        self.paths: list[list[Point]] = []

    def classify(self, points: Sequence[Point]) -> Recognition:
        self.paths.append(list(points))
        return Recognition(Shape.SPIKES, self.confidence)


def test_a_sure_gesture_is_mirrored_and_the_answer_points_at_its_shape() -> None:
    rec = Recording(0.9)
    p = play(make_tester(social=False), drag(1.0, ZIGZAG, 4.0, 5.5), recognizer=rec)
    (gesture,) = p.of("shape", window="gesture")
    assert gesture["shape"] == "spikes" and gesture["confidence"] == 0.9
    assert (gesture["window_start"], gesture["window_end"]) == (1.0, 5.5)
    # the recogniser got the whole path: from the hold's (0, 0) to the zig-zag's end
    final = rec.paths[-1]
    assert final[0] == (0.0, 0.0) and final[-1] == (1200.0, 0.0)
    assert max(x for x, _ in final) == 1200.0 and len(final) == gesture["points"]
    (answer,) = p.starts("creativity")
    assert answer["shape"] == "spikes" and answer["t"] == 7.5  # after the 2 s hello
    seq = {r["seq"]: r for r in p.records}
    creativity = next(r for r in p.records if r.get("role") == "creativity")
    assert seq[creativity["cause"]]["window"] == "gesture"
    # while held: provisional shapes of the path so far (at 4.0 s), never answered
    held = p.of("shape", window="held")
    assert [(h["t"], h["window_start"], h["provisional"]) for h in held] == [(4.0, 1.0, True)]


@pytest.mark.parametrize(
    ("points", "confidence", "reason"),
    [(TINY, 0.9, "too_small"), (ZIGZAG, 0.45, "unsure"), ("[[0, 0], [500, 0]]", 0.9, "")],
)
def test_an_unsure_too_small_or_too_short_gesture_gets_no_creativity(
    points: str, confidence: float, reason: str
) -> None:
    # a 500-count line in 0.1 s: 11 positions at 100 per second, too short
    seconds = 0.1 if not reason else 3.0
    rec = Recording(confidence)
    p = play(make_tester(social=False), drag(1.0, points, seconds, 4.5), recognizer=rec)
    (gesture,) = p.of("shape", window="gesture")
    assert gesture["shape"] == "none"
    assert gesture["reason"] == (reason or "too_short")
    assert not p.starts("creativity")
    if reason != "unsure":
        assert len(rec.paths) <= 1  # too small / short: not even asked at release
    # with social responses, the robot answers socially instead
    p2 = play(make_tester(social=True), drag(1.0, points, seconds, 4.5), recognizer=rec)
    assert not p2.starts("creativity") and len(p2.starts("social")) == 1


def test_a_gesture_answers_its_own_touch_not_an_earlier_one() -> None:
    rec = Recording(0.9)
    scenario = drag(1.0, ZIGZAG, 3.0, 4.5) + drag(20.0, TINY, 2.0, 22.5)
    p = play(make_tester(social=False), scenario, recognizer=rec)
    assert [g["shape"] for g in p.of("shape", window="gesture")] == ["spikes", "none"]
    assert [c["t"] for c in p.starts("creativity")] == [6.5]  # the tiny one gets none


def test_a_very_long_touch_answers_its_last_seconds() -> None:
    rec = FixedRecognizer(Shape.LOOPS, confidence=0.9)
    p = play(make_tester(social=False), drag(1.0, ZIGZAG, 20.0, 21.5), recognizer=rec)
    (gesture,) = p.of("shape", window="gesture")
    seconds = GestureLimits().seconds
    assert gesture["window_end"] == 21.5
    # the last positions are at 21.1 s (the drag ends), so the part starts 12 s before
    assert gesture["window_start"] == pytest.approx(21.1 - seconds, abs=0.021)
    assert gesture["points"] == pytest.approx(seconds * 50, abs=2)  # one per 50 Hz tick


def test_recognition_is_a_character_option_and_bad_values_are_refused() -> None:
    text = 'name = "x"\n[general]\nrecognition = "%s"\n'
    assert load_character_text(text % "windows", "x.toml").general.recognition == "windows"
    with pytest.raises(CharacterError) as info:
        load_character_text(text % "window", "x.toml")
    assert "general.recognition: 'window' is not one of gesture, windows" in info.value.problems
