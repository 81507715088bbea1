"""The session log of schema 2: header, seq/wall/cause, sync, no overwrite, truncation."""

from __future__ import annotations

import json
import random
import re
from datetime import datetime
from pathlib import Path
from typing import Any

import pytest

from tests.research.research_helpers import CONSENT, run_session
from yolo_robot.errors import LogError
from yolo_robot.events import Event, EventType
from yolo_robot.log import SCHEMA_VERSION, SessionLog, read_log
from yolo_robot.research.model import load_session
from yolo_robot.research.study import StudyError, StudyInfo


def test_header_and_every_event(tmp_path: Path) -> None:
    study = StudyInfo("P07", "contrast-first", "E2", study_mode=True, consent_date=CONSENT)
    records = list(read_log(run_session(tmp_path, study=study)))
    head = records[0]
    assert head["type"] == "session_start" and head["schema_version"] == SCHEMA_VERSION == 2
    for key in ("session_id", "software", "character", "seed", "started_at"):
        assert head[key]
    assert (head["participant_id"], head["condition"], head["experimenter"]) == (
        "P07",
        "contrast-first",
        "E2",
    )
    assert datetime.fromisoformat(head["started_at"]).utcoffset() is not None
    assert [r["seq"] for r in records] == list(range(len(records)))
    for r in records:
        assert isinstance(r["t"], float | int)
        assert datetime.fromisoformat(r["wall"]).utcoffset() is not None
    assert records[-1]["type"] == "session_end"


def test_behaviours_pair_and_name_their_cause(tmp_path: Path) -> None:
    records = list(read_log(run_session(tmp_path)))
    by_seq = {r["seq"]: r for r in records}
    starts = {r["id"]: r for r in records if r["type"] == "behavior_start"}
    ends = {r["id"]: r for r in records if r["type"] == "behavior_end"}
    assert starts.keys() == ends.keys()
    for i, s in starts.items():
        assert ends[i]["name"] == s["name"] and ends[i]["t"] >= s["t"]
        assert "cause" in s, s
        cause = by_seq[s["cause"]]
        assert cause["seq"] < s["seq"] and cause["t"] <= s["t"]
        expected = {
            "touch_start": {"touch_start"},
            "first_touch": {"touch_end"},
            "touch_end": {"touch_end", "shape"},  # a creativity answers the gesture's shape
            "attention_timer": {"touch_end", "behavior_start"},
            "nothing_due": {"behavior_end"},
            "story_end": {"story_end"},
            "sync_start": {"sync"},
            "sync_end": {"sync"},
        }[s["trigger"]]
        assert cause["type"] in expected, (s, cause)
    # a response's cause is the touch that earned it (a creativity's: the gesture's shape,
    # whose cause is that touch)
    for s in starts.values():
        if s["role"] in ("social", "creativity"):
            cause = by_seq[s["cause"]]
            if s["role"] == "creativity":
                assert cause["type"] == "shape" and cause["window"] == "gesture"
                assert cause["shape"] == s["shape"]
                cause = by_seq[cause["cause"]]
            assert cause["type"] == "touch_end" and cause["duration"] > 1.0


def test_sync_flashes_before_first_touch_and_after_goodbye(tmp_path: Path) -> None:
    records = list(read_log(run_session(tmp_path)))
    syncs = [r for r in records if r["type"] == "sync"]
    assert [s["which"] for s in syncs] == ["start", "end"]
    first_touch = next(r for r in records if r["type"] == "touch_start")
    assert syncs[0]["t"] == 0.0 and syncs[0]["flashes"][-1][1] < first_touch["t"]
    goodbye_end = next(r for r in records if r["type"] == "behavior_end" and r["role"] == "goodbye")
    assert syncs[1]["t"] >= goodbye_end["t"]
    assert len(syncs[0]["flashes"]) == 3
    sync_ends = [r for r in records if r["type"] == "behavior_end" and r["role"] == "sync"]
    assert [r["outcome"] for r in sync_ends] == ["completed", "completed"]
    # nothing but the sync runs before the first touch (spec §5 rule 1, study-mode exception)
    before = [r for r in records if r["type"] == "behavior_start" and r["t"] < first_touch["t"]]
    assert [r["role"] for r in before] == ["sync"]


def test_no_sync_outside_study_mode(tmp_path: Path) -> None:
    records = list(read_log(run_session(tmp_path, study=StudyInfo())))
    assert not [r for r in records if r["type"] == "sync"]
    assert records[0]["participant_id"] is None


def test_no_name_anywhere_when_none_given(tmp_path: Path) -> None:
    path = run_session(tmp_path, study=StudyInfo(), name="session.jsonl")
    text = path.read_text()
    for word in ('name": "Emma', "participant_name", "child_name"):
        assert word not in text
    head = json.loads(text.splitlines()[0])
    assert head["participant_id"] is None and head["experimenter"] is None


@pytest.mark.parametrize("bad", ["Emma", "Emma Smith", "", "P 07", "x" * 41, "P07\n"])
def test_name_like_participant_ids_are_refused(bad: str) -> None:
    with pytest.raises(StudyError):
        StudyInfo(participant_id=bad)


def test_study_mode_needs_a_participant() -> None:
    with pytest.raises(StudyError):
        StudyInfo(study_mode=True)


def test_logs_are_never_overwritten(tmp_path: Path) -> None:
    first = run_session(tmp_path, name="same.jsonl")
    before = first.read_bytes()
    second = run_session(tmp_path, name="same.jsonl")
    assert second != first and second.exists()
    assert first.read_bytes() == before
    assert second.name == "same-2.jsonl"


def test_cause_only_for_written_events(tmp_path: Path) -> None:
    log = SessionLog(tmp_path / "x.jsonl", wall_clock=lambda: "2026-01-01T00:00:00.000+01:00")
    log.open()
    a = Event(0.0, EventType.TOUCH_END, {"duration": 2.0})
    log.write(a)
    rec = log.write(Event(0.5, EventType.BEHAVIOR_START, {"id": 1}, cause=a))
    orphan = log.write(
        Event(0.6, EventType.BEHAVIOR_START, {"id": 2}, cause=Event(0.0, EventType.ERROR))
    )
    log.close()
    assert rec["cause"] == 0 and "cause" not in orphan
    assert rec["wall"] == "2026-01-01T00:00:00.000+01:00"


def test_log_cut_at_any_byte_is_read(tmp_path: Path) -> None:
    path = run_session(tmp_path, scenario="taps")
    data = path.read_bytes()
    full = list(read_log(path))
    rng = random.Random(5)
    cuts = [rng.randrange(1, len(data)) for _ in range(40)] + [len(data) - 1, 1]
    for cut in cuts:
        part = tmp_path / f"cut{cut}.jsonl"
        part.write_bytes(data[:cut])
        if b"\n" not in data[:cut]:  # not even the header is whole: nothing to read
            with pytest.raises(LogError, match="no session events"):
                read_log(part)
            continue
        got = list(read_log(part))
        assert got == full[: len(got)]
        assert len(got) >= data[:cut].count(b"\n") - 1
        session = load_session(part)  # every reader builds on read_log
        assert session.end_reason in ("truncated", full[-1]["reason"])


def test_every_field_and_type_is_documented(shipped_logs: list[Path]) -> None:
    doc = (Path(__file__).parents[2] / "docs" / "log-schema.md").read_text()
    documented = set(re.findall(r"`([a-z_0-9]+)`", doc))
    for log in shipped_logs:
        for r in read_log(log):
            assert r["type"] in documented, r["type"]
            missing = set(r) - documented
            assert not missing, (r["type"], missing)


def test_no_free_text_when_no_participant_given(tmp_path: Path) -> None:
    """Without study options, no field can carry a person's name: all are null or known."""
    path = run_session(tmp_path, study=StudyInfo(), name="anon.jsonl")
    head = next(read_log(path))
    assert all(head[k] is None for k in ("participant_id", "condition", "experimenter"))
    # the character as played is the creator's text, kept so the session can be audited
    # and re-run; it is the same for every child who plays it
    allowed_free = {
        "wall",
        "started_at",
        "session_id",
        "software",
        "versions",
        "message",
        "character_toml",
    }
    words = {"session_start", "sync", "touch_start", "touch_end", "shape", "phase", "path"}
    for r in read_log(path):
        for k, v in r.items():
            if isinstance(v, str) and k not in allowed_free:
                assert re.fullmatch(r"[a-z0-9_.\[\]+()#,-]+", v.lower()), (k, v)
        assert r["type"] in words | {"behavior_start", "behavior_end", "story_end", "session_end"}


def test_a_full_disk_ends_the_session_with_one_clear_message(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from yolo_robot.apps.cli import main

    class FullDisk:
        """A log file on a disk that fills up after a few events."""

        def __init__(self, real: Any) -> None:
            self.real, self.lines = real, 0

        def write(self, text: str) -> int:
            self.lines += 1
            if self.lines > 5:
                raise OSError(28, "No space left on device")
            return int(self.real.write(text))

        def __getattr__(self, name: str) -> Any:
            return getattr(self.real, name)

    real_open = SessionLog.open

    def open_on_full_disk(self: SessionLog) -> None:
        real_open(self)
        self._file = FullDisk(self._file)  # type: ignore[assignment]

    monkeypatch.setattr(SessionLog, "open", open_on_full_disk)
    log = tmp_path / "s.jsonl"
    assert main(["simulate", "-q", "--seed", "1", "--log", str(log)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if "error" in line]
    assert errors == [
        f"yolo-robot: error: cannot write the session log {log}: No space left on device "
        "(event 5 and later are not in the file)"
    ]
    assert len(list(read_log(log))) == 5  # what was written before stays readable


def test_sync_marks_on_a_log_cut_short_is_a_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yolo_robot.apps.cli import main

    log = run_session(tmp_path, "taps", study=StudyInfo("P07", sync=True))
    data = log.read_bytes()
    cut = tmp_path / "cut.jsonl"
    cut.write_bytes(data[: len(data) * 2 // 3])  # the end sync pattern never came
    args = ["export", str(cut), "--to", "csv", "--sync-marks", "1", "30"]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert f"{cut}: --sync-marks needs a start and an end sync pattern in the log (found 1" in err


def test_a_file_whose_only_line_is_cut_short_is_not_called_empty(tmp_path: Path) -> None:
    part = tmp_path / "bad.jsonl"
    part.write_text("{bad\n")
    with pytest.raises(LogError, match="line 1: no session events: its only line") as info:
        read_log(part)
    assert "empty" not in str(info.value)
    (tmp_path / "empty.jsonl").write_text("\n")
    with pytest.raises(LogError, match="it is empty"):
        read_log(tmp_path / "empty.jsonl")
