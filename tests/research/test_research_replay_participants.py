"""Replay in time, and deleting one participant's data (and nobody else's)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tests.research.research_helpers import consented, run_session
from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.research.participants import (
    delete_participant,
    find_sessions_by_participant,
    participant_files,
)
from yolo_robot.research.replay import replay, replay_timed
from yolo_robot.research.study import StudyError, StudyInfo


class FakeTime:
    def __init__(self) -> None:
        self.now = 100.0
        self.slept: list[float] = []

    def clock(self) -> float:
        return self.now

    def sleep(self, s: float) -> None:
        self.slept.append(s)
        self.now += s


def test_replay_waits_until_each_event_is_due() -> None:
    records = [{"t": 0.0, "type": "a"}, {"t": 1.0, "type": "b"}, {"t": 3.0, "type": "c"}]
    ft = FakeTime()
    got = list(replay_timed(records, speed=2.0, sleep=ft.sleep, clock=ft.clock))
    assert got == records
    assert ft.slept == pytest.approx([0.5, 1.0])
    ft2 = FakeTime()
    assert list(replay_timed(records, fast=True, sleep=ft2.sleep, clock=ft2.clock)) == records
    assert ft2.slept == []


def test_replay_command_prints_the_session(
    shipped_logs: list[Path], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["replay", str(shipped_logs[1]), "--fast"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(list(read_log(shipped_logs[1])))
    assert any("touch" in line for line in lines)


def test_replay_function_for_the_panel(shipped_logs: list[Path]) -> None:
    seen: list[str] = []
    n = replay(shipped_logs[0], lambda r: seen.append(r["type"]), fast=True)
    assert n == len(seen) and seen[0] == "session_start"


def test_delete_a_participant(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    logs = tmp_path / "logs"
    (logs / "P01").mkdir(parents=True)
    (logs / "P02").mkdir(parents=True)
    a = run_session(logs / "P01", "taps", study=consented("P01"))
    b = run_session(logs / "P02", "taps", study=consented("P02"))
    stray = run_session(logs, "taps", study=StudyInfo("P01"), name="elsewhere.jsonl")
    assert main(["export", str(a), "--to", "csv"]) == 0
    bids = tmp_path / "bids"
    assert main(["export", str(a), str(b), "--to", "bids", "--out", str(bids)]) == 0
    found = find_sessions_by_participant(logs)
    assert sorted(found["P01"]) == sorted([a, stray]) and found["P02"] == [b]
    doomed = participant_files(logs, "P01")
    assert a.with_suffix(".csv") in doomed and any(p.name.startswith("sub-P01") for p in doomed)
    assert main(["participants", "delete", "P01", "--logs", str(logs), "--yes"]) == 0
    assert not a.exists() and not stray.exists() and not (logs / "P01").exists()
    assert b.exists()
    # the dataset keeps P02; P01's folder is gone, the shared participants.tsv is named
    assert not (bids / "sub-P01").exists() and list((bids / "sub-P02").rglob("*_events.tsv"))
    assert "participants.tsv" in capsys.readouterr().err
    assert "P01" not in find_sessions_by_participant(logs)
    assert not list(logs.rglob("*P01*"))
    capsys.readouterr()
    assert main(["participants", "list", "--logs", str(logs)]) == 0
    assert "P02" in capsys.readouterr().out
    shutil.rmtree(logs)
    # without any log left, P02's BIDS files are still P02's: the dataset records sub-P02
    p02 = sorted(p for p in (bids / "sub-P02").rglob("*") if p.is_file())
    gone = delete_participant(tmp_path, "P02")
    assert gone.deleted == p02 and gone.rewritten == [bids / "participants.tsv"]
    rows = (bids / "participants.tsv").read_text(encoding="utf-8").splitlines()
    assert [r.split("\t")[0] for r in rows] == ["participant_id"]
    assert delete_participant(tmp_path, "P02").deleted == []


def test_delete_searches_more_folders_and_names_what_it_cannot_reach(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    logs, videos, reports, usb = (tmp_path / d for d in ("logs", "videos", "reports", "usb"))
    for d in (logs / "P01", logs / "P02", videos, usb):
        d.mkdir(parents=True)
    a = run_session(logs / "P01", "taps", study=consented("P01"))
    b = run_session(logs / "P02", "taps", study=consented("P02"))
    (videos / "child-a.mp4").write_bytes(b"")
    (videos / "child-b.mp4").write_bytes(b"")
    for log, video in ((a, "child-a.mp4"), (b, "child-b.mp4")):
        assert main(["export", str(log), "--to", "elan", "--video", str(videos / video)]) == 0
    # an export to a drive that is later unplugged: known, but out of reach
    assert main(["export", str(a), "--to", "csv", "--out", str(usb)]) == 0
    shutil.rmtree(usb)
    assert main(["report", str(a), str(b), "--out", str(reports)]) == 0
    # a table someone made by hand from both children's logs
    (videos / "notes.csv").write_text("participant,score\nP01,3\nP02,4\n", encoding="utf-8")
    capsys.readouterr()

    # the ELAN file beside the video is named after the video, but the export recorded it
    assert videos / "child-a.eaf" in participant_files(logs, "P01")
    # a coder's copy saved under another name is found only by searching (its session id)
    coded = videos / "coding" / "child-a-coded-by-E2.eaf"
    coded.parent.mkdir()
    shutil.copy(videos / "child-a.eaf", coded)
    assert coded not in participant_files(logs, "P01")
    assert coded in participant_files(logs, "P01", [videos])
    also = ["--also", str(videos), "--also", str(reports)]
    code = main(["participants", "delete", "P01", "--logs", str(logs), *also, "--yes"])
    assert code == 0
    err = capsys.readouterr().err
    assert not a.exists() and not (videos / "child-a.eaf").exists() and not coded.exists()
    assert b.exists() and (videos / "child-b.eaf").exists()  # the other child's stay
    assert (reports / "report.html").exists() and (videos / "notes.csv").exists()
    warnings = [line for line in err.splitlines() if "warning" in line]
    assert any(str(reports / "report.html") in w and "regenerate" in w for w in warnings)
    assert any(str(usb / f"{a.stem}.csv") in w and "cannot be reached" in w for w in warnings)
    assert any(str(videos / "notes.csv") in w and "mentions P01" in w for w in warnings)
    assert not any("figures.json" in w for w in warnings)  # part of the report named above
    assert "only " in warnings[-1] and "session ids" in warnings[-1]


def _relabel(log: Path, participant: str) -> Path:
    """A log as an older version wrote it, with a code that is not a BIDS label."""
    lines = log.read_text(encoding="utf-8").splitlines()
    head = json.loads(lines[0])
    head["participant_id"] = participant
    log.write_text("\n".join([json.dumps(head), *lines[1:]]) + "\n", encoding="utf-8")
    return log


def test_codes_that_are_not_bids_labels_are_refused_and_never_share_a_label(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for code in ("P-07", "P_07", "P.07"):
        # even a study whose code pattern allows them: BIDS does not
        with pytest.raises(StudyError, match="not a BIDS label: use letters and digits only"):
            StudyInfo(code, participant_pattern=r"P[-_.]07")
        with pytest.raises(StudyError, match="participant-code pattern"):
            StudyInfo(code)
    assert main(["simulate", "-q", "--participant", "P-07", "--seed", "1"]) == 1
    assert "does not match the study's participant-code pattern" in capsys.readouterr().err
    logs = tmp_path / "logs"
    (logs / "P07").mkdir(parents=True)
    mine = run_session(logs / "P07", "taps", study=consented("P07"))
    other = _relabel(run_session(logs, "taps", study=StudyInfo("P08"), name="old.jsonl"), "P-07")
    bids = tmp_path / "bids"
    assert main(["export", str(mine), "--to", "bids", "--out", str(bids)]) == 0
    # refused, not made sub-P07
    assert main(["export", str(other), "--to", "bids", "--out", str(bids)]) == 1
    assert "'P-07' is not a BIDS label" in capsys.readouterr().err
    bids_files = sorted(p.name for p in bids.rglob("sub-*") if p.is_file())
    assert len(bids_files) == 4 and all(n.startswith("sub-P07_") for n in bids_files)
    # deleting P-07 matches that code exactly: P07's log and BIDS files stay
    assert main(["participants", "delete", "P-07", "--logs", str(logs), "--yes"]) == 0
    assert not other.exists()
    assert mine.exists()
    assert sorted(p.name for p in bids.rglob("sub-*") if p.is_file()) == bids_files


def test_delete_with_relative_folders_counts_each_file_once_and_is_idempotent(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    logs = Path("logs")
    (logs / "P01").mkdir(parents=True)
    a = run_session(
        tmp_path / "logs" / "P01",
        "taps",
        study=consented("P01"),
    )
    for to in ("csv", "elan", "bids"):
        if to == "elan":
            pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
        assert main(["export", str(a.relative_to(tmp_path)), "--to", to]) == 0
    files = participant_files(logs, "P01", [Path("logs")])
    assert len(files) == len(set(files)) == len({f.resolve() for f in files})
    # the BIDS dataset (./bids) holds P01's own folder and the shared participants.tsv
    own_bids = [p.resolve() for p in (tmp_path / "bids" / "sub-P01").rglob("*") if p.is_file()]
    on_disk = sorted([*(p.resolve() for p in (tmp_path / "logs" / "P01").iterdir()), *own_bids])
    assert sorted(files) == on_disk  # every file, each once (the manifest too)
    capsys.readouterr()
    monkeypatch.setattr("builtins.input", lambda prompt: print(prompt) or "y")
    assert main(["participants", "delete", "P01", "--logs", "logs", "--also", "logs"]) == 0
    out, err = capsys.readouterr()
    assert f"delete these {len(on_disk)} file(s) and rewrite 1? [y/N]" in out
    assert f"deleted {len(on_disk)} file(s) of participant P01" in err
    assert "could not delete" not in err and not (tmp_path / "logs" / "P01").exists()
    # a second run: nothing left, nothing fails
    assert main(["participants", "delete", "P01", "--logs", "logs", "--yes"]) == 0
    assert delete_participant(logs, "P01").deleted == []


def test_delete_reports_what_it_could_not_delete(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    logs = tmp_path / "logs"
    (logs / "P01").mkdir(parents=True)
    a = run_session(logs / "P01", "taps", study=consented("P01"))
    real_unlink = Path.unlink

    def unlink(self: Path, missing_ok: bool = False) -> None:
        if self.suffix == ".jsonl":
            raise PermissionError(13, "Permission denied")
        real_unlink(self, missing_ok)

    monkeypatch.setattr(Path, "unlink", unlink)
    result = delete_participant(logs, "P01")
    assert result.failed == [(a, "Permission denied")] and not result.complete
    assert main(["participants", "delete", "P01", "--logs", str(logs), "--yes"]) == 1
    err = capsys.readouterr().err
    assert f"could not delete {a}: Permission denied" in err
    assert "1 file(s) of participant P01 could not be deleted" in err
