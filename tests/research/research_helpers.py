"""Helpers of the research tests: run shipped scenarios to logs with a stand-in recogniser."""

from __future__ import annotations

import itertools
import random
from collections.abc import Sequence
from pathlib import Path

from yolo_robot.behaviors.sync import SyncFlash
from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.characters import find_character
from yolo_robot.clock import VirtualClock
from yolo_robot.log import SessionLog
from yolo_robot.research.study import StudyInfo
from yolo_robot.scenario import find_scenario
from yolo_robot.session import Session
from yolo_robot.shapes.base import Point, Recognition
from yolo_robot.vocab import Shape


class StubRecognizer:
    """Straight when the path is flat, spikes otherwise: enough to exercise shape events."""

    def classify(self, points: Sequence[Point]) -> Recognition:
        ys = [p[1] for p in points]
        xs = [p[0] for p in points]
        if max(xs) - min(xs) == 0 and max(ys) - min(ys) == 0:
            return Recognition(Shape.NONE, 0.0)
        flat = (max(ys) - min(ys)) <= 0.2 * max(1.0, max(xs) - min(xs))
        return Recognition(Shape.STRAIGHT if flat else Shape.SPIKES, 0.9)


#: A guardian's consent date: study mode needs one (any past day will do in tests).
CONSENT = "2026-05-01"
#: The same on the command line.
CONSENT_ARGS = ("--consent-date", CONSENT)


def consented(participant: str, condition: str | None = None) -> StudyInfo:
    """A study-mode session's metadata with the guardian's consent recorded."""
    return StudyInfo(participant, condition, study_mode=True, consent_date=CONSENT)


_counter = itertools.count()


def run_session(
    folder: Path,
    scenario: str = "football",
    character: str = "exuberant",
    seed: int = 3,
    study: StudyInfo | None = None,
    name: str | None = None,
) -> Path:
    """Run one virtual-time session and return its log path."""
    sc = find_scenario(scenario)
    ch = find_character(character)
    study = study or StudyInfo(
        participant_id="P07", condition="mirror", study_mode=True, consent_date=CONSENT
    )
    path = folder / (name or f"{scenario}-{next(_counter)}.jsonl")
    log = SessionLog(path)
    session = Session(
        clock=VirtualClock(),
        character=ch,
        body=SimBody(SimWorld(sc.child_actions(random.Random(seed)))),
        recognizer=StubRecognizer(),
        seed=seed,
        log=log,
        max_seconds=sc.last_time + ch.creativity.total_seconds + 600,
        metadata={"scenario": sc.name, **study.header()},
        sync=SyncFlash() if study.sync_on else None,
    )
    session.run()
    assert log.path is not None
    return log.path
