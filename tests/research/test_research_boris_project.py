"""The BORIS project export: read back as JSON, paired the way BORIS pairs, vs the log."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from tests.research.research_helpers import CONSENT, run_session
from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.research.boris import (
    ETHOGRAM,
    check_boris_project,
    observation_intervals,
)
from yolo_robot.research.study import StudyInfo


@pytest.fixture(scope="module")
def log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    study = StudyInfo(
        "P07", "contrast-first", study_mode=True, consent_date=CONSENT, assent="yes", age="6-8"
    )
    return run_session(tmp_path_factory.mktemp("boris"), "football", seed=4, study=study)


def _raw(log: Path) -> list[dict[str, Any]]:
    return list(read_log(log))


def test_project_round_trips_and_matches_the_log(
    log: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["export", str(log), "--to", "boris-project", "--out", str(tmp_path)]) == 0
    out = tmp_path / f"{log.stem}.boris"
    assert str(out) in capsys.readouterr().out
    assert check_boris_project(out) == []
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert doc["project_format_version"] == "7.0"
    codes = {b["code"]: b for b in doc["behaviors_conf"].values()}
    assert set(codes) == set(ETHOGRAM)
    assert codes["touch"]["type"] == "State event" and codes["creativity"]["modifiers"]
    assert {s["name"] for s in doc["subjects_conf"].values()} >= {"robot", "child"}
    raw = _raw(log)
    head = raw[0]
    ((oid, obs),) = doc["observations"].items()
    assert head["session_id"] in oid and obs["type"] == "LIVE"
    assert obs["independent_variables"] == {
        "participant": "P07",
        "condition": "contrast-first",
        "session": head["session_id"],
        "experimenter": "",
        "character": head["character"],
        "character_sha256": head["character_sha256"],
        "seed": str(head["seed"]),
        "age": "6-8",
        "assent": "yes",
    }
    assert all(len(e) == 5 for e in obs["events"])
    spans = observation_intervals(obs)
    assert all(stop > start for *_, start, stop in spans)  # every state paired

    # touches: exactly the log's touch_start / touch_end times (to the ms)
    starts = [r["t"] for r in raw if r["type"] == "touch_start"]
    ends = [r["t"] for r in raw if r["type"] == "touch_end"]
    touches = sorted((a, b) for s, c, _, a, b in spans if c == "touch")
    assert len(touches) == len(starts) > 0
    for (a, b), t0, t1 in zip(touches, starts, ends, strict=True):
        assert a == pytest.approx(t0, abs=0.0015) and b == pytest.approx(t1, abs=0.0015)

    # behaviours: one state per behaviour_start (sync flashes aside), coded by role,
    # the behaviour's name first in the comment (then, for creativity, the shape it
    # answered), technique first in the modifiers for creativity
    logged = sorted(
        (r["t"], r["role"], r["name"], r.get("technique"))
        for r in raw
        if r["type"] == "behavior_start" and r["role"] != "sync"
    )
    rows = {(e[0], e[2]): e for e in obs["events"]}
    coded = sorted(
        (a, c, rows[(a, c)][4].split(";")[0], m.split("|")[0] if c == "creativity" else None)
        for s, c, m, a, b in spans
        if s == "robot" and c != "sync"
    )
    assert len(coded) == len(logged)
    for (a, code, name, tech), (t, role, lname, ltech) in zip(coded, logged, strict=True):
        assert (code, name) == (role, lname) and a == pytest.approx(t, abs=0.0015)
        if role == "creativity":
            assert tech == ltech
    answers = [e[4].split("; answers ")[1] for e in obs["events"] if "; answers " in e[4]]
    creative = [r for r in raw if r["type"] == "behavior_start" and r["role"] == "creativity"]
    assert len(answers) == 2 * len(creative)  # its start and stop rows
    assert {a.split(" ")[0] for a in answers} == {r["shape"] for r in creative}
    # sync: the 3 + 3 flashes as states of the robot, modifier start / end
    sync = [m for s, c, m, *_ in spans if c == "sync"]
    assert sync == ["start"] * 3 + ["end"] * 3
    phases = [m for s, c, m, *_ in spans if c == "phase"]
    assert set(phases) <= {"rising_action", "climax", "falling_action"} and phases


def test_media_project_links_the_video_and_shifts_time(log: Path, tmp_path: Path) -> None:
    video = tmp_path / "P07-session.mp4"
    video.write_bytes(b"")
    args = ["export", str(log), "--to", "boris-project", "--video", str(video)]
    assert main([*args, "--offset", "10", "--out", str(tmp_path)]) == 0
    out = tmp_path / f"{log.stem}.boris"
    assert check_boris_project(out) == []
    ((_, obs),) = json.loads(out.read_text(encoding="utf-8"))["observations"].items()
    assert obs["type"] == "MEDIA" and obs["file"]["1"] == [str(video.resolve())]
    assert all(len(e) == 6 and e[5] == "NA" for e in obs["events"])
    first_touch = next(r["t"] for r in _raw(log) if r["type"] == "touch_start")
    touch = min(e[0] for e in obs["events"] if e[2] == "touch")
    assert touch == pytest.approx(first_touch + 10, abs=0.0015)


def test_project_check_catches_problems(tmp_path: Path) -> None:
    doc = {
        "project_format_version": "7.0",
        "behaviors_conf": {
            "0": {"code": "touch", "type": "State event", "modifiers": ""},
            "1": {
                "code": "shape",
                "type": "State event",
                "modifiers": {"0": {"name": "shape", "type": 0, "values": ["spikes"]}},
            },
        },
        "subjects_conf": {"0": {"name": "child"}},
        "independent_variables": {"0": {"label": "participant"}},
        "observations": {
            "o": {
                "type": "LIVE",
                "independent_variables": {},
                "events": [
                    [1.0, "child", "touch", "", ""],
                    [0.5, "child", "touch", "", ""],
                    [2.0, "ghost", "wave", "", ""],
                    [3.0, "child", "shape", "blob", ""],
                    [4.0, "child", "shape", "blob", ""],
                    [5.0, "child", "touch", "", ""],
                ],
            }
        },
    }
    bad = tmp_path / "bad.boris"
    bad.write_text(json.dumps(doc), encoding="utf-8")
    problems = check_boris_project(bad)
    assert any("not a number in order" in p for p in problems)
    assert any("subject 'ghost'" in p for p in problems)
    assert any("code 'wave'" in p for p in problems)
    assert any("modifier 'blob'" in p for p in problems)
    assert any("not stopped" in p for p in problems)
    assert any("independent variables" in p for p in problems)
