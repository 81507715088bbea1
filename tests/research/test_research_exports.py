"""Every export read back by the tool's own reader and compared with the log itself."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import pytest

from tests.research.research_helpers import CONSENT, run_session
from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.research.elan import check_eaf
from yolo_robot.research.exports import (
    CSV_COLUMNS,
    ExportError,
    export_logs,
)
from yolo_robot.research.model import VideoSync, load_session
from yolo_robot.research.study import StudyInfo


@pytest.fixture(scope="module")
def log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    study = StudyInfo(
        participant_id="P07",
        condition="mirror",
        experimenter="E2",
        study_mode=True,
        consent_date=CONSENT,
    )
    return run_session(tmp_path_factory.mktemp("exp"), "football", seed=4, study=study)


def _raw(log: Path) -> list[dict[str, Any]]:
    return list(read_log(log))


def _raw_touches(records: list[dict[str, Any]]) -> list[tuple[float, float]]:
    """(start, end) of each touch, straight from the events."""
    starts = [r["t"] for r in records if r["type"] == "touch_start"]
    ends = [r["t"] for r in records if r["type"] == "touch_end"]
    return list(zip(starts, ends, strict=True))


def _raw_behaviours(records: list[dict[str, Any]]) -> list[tuple[float, float, str, str]]:
    ends = {r["id"]: r["t"] for r in records if r["type"] == "behavior_end"}
    return [
        (r["t"], ends[r["id"]], r["name"], r["role"])
        for r in records
        if r["type"] == "behavior_start" and r["role"] != "sync"
    ]


def test_csv_is_tidy_and_matches_the_log(log: Path, tmp_path: Path) -> None:
    (out,) = export_logs([log], "csv", out=tmp_path, offset=2.5)
    with out.open(newline="") as f:
        reader = csv.DictReader(f)
        assert tuple(reader.fieldnames or ()) == CSV_COLUMNS
        rows = list(reader)
    records = _raw(log)
    head = records[0]
    assert {(r["participant"], r["session"], r["condition"]) for r in rows} == {
        (head["participant_id"], head["session_id"], head["condition"])
    }
    touches = [
        v
        for r in rows
        if r["tier"] == "touch"
        for v in (float(r["onset"]), float(r["onset"]) + float(r["duration"]))
    ]
    expected = [v + 2.5 for pair in _raw_touches(records) for v in pair]
    assert touches == pytest.approx(expected, abs=1e-3)
    behaviors = [
        (float(r["onset"]), r["value"], r["role"], r["technique"])
        for r in rows
        if r["tier"] == "behaviour"
    ]
    raw = _raw_behaviours(records)
    assert [(b[1], b[2]) for b in behaviors] == [(b[2], b[3]) for b in raw]
    assert [b[0] for b in behaviors] == pytest.approx([b[0] + 2.5 for b in raw], abs=1e-3)
    techniques = [r.get("technique", "") for r in records if r["type"] == "behavior_start"]
    assert sorted(b[3] for b in behaviors if b[3]) == sorted(t for t in techniques if t)
    shapes = [r["value"] for r in rows if r["tier"] == "shape"]
    answers = [r for r in records if r["type"] == "shape" and not r.get("provisional")]
    assert shapes == [r["shape"] for r in answers if r["shape"] != "none"]
    phases = [r["value"] for r in rows if r["tier"] == "phase"]
    assert phases == [r["phase"] for r in records if r["type"] == "phase"]


def test_elan_read_back_by_pympi(log: Path, tmp_path: Path) -> None:
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    from pympi.Elan import Eaf

    video = tmp_path / "P07-session.mp4"
    video.write_bytes(b"")
    (out,) = export_logs([log], "elan", video=video, offset=12.345)
    assert out == tmp_path / "P07-session.eaf"  # next to the video
    assert check_eaf(out) == []
    eaf = Eaf(str(out))
    assert set(eaf.get_tier_names()) == {
        "robot behaviour",
        "robot role",
        "robot technique",
        "robot answered shape",
        "child touch",
        "shape",
        "shape confidence",
        "shape window",
        "phase",
        "sync",
        "robot faults",
    }
    assert eaf.get_annotation_data_for_tier("robot faults") == []  # a simulated robot: none
    (linked,) = eaf.get_linked_files()
    assert linked["MEDIA_URL"] == video.resolve().as_uri()
    records = _raw(log)
    touches = sorted(eaf.get_annotation_data_for_tier("child touch"))
    expected = [
        (round((a + 12.345) * 1000), round((b + 12.345) * 1000)) for a, b in _raw_touches(records)
    ]
    assert [(a, b) for a, b, _ in touches] == expected
    assert all(isinstance(a, int) for a, _, _ in touches)
    behaviors = sorted(eaf.get_annotation_data_for_tier("robot behaviour"))
    raw = _raw_behaviours(records)
    assert [v for _, _, v in behaviors] == [b[2] for b in raw]
    roles = sorted(eaf.get_ref_annotation_data_for_tier("robot role"))
    assert [r[2] for r in roles] == [b[3] for b in raw]
    techniques = [r[2] for r in eaf.get_ref_annotation_data_for_tier("robot technique")]
    assert sorted(techniques) == sorted(
        r["technique"] for r in records if r["type"] == "behavior_start" and "technique" in r
    )
    flashes = sorted(eaf.get_annotation_data_for_tier("sync"))
    syncs = [r for r in records if r["type"] == "sync"]
    assert [a for a, _, _ in flashes] == [
        round((f[0] + 12.345) * 1000) for s in syncs for f in s["flashes"]
    ]


def test_elan_check_catches_problems(log: Path, tmp_path: Path) -> None:
    (out,) = export_logs([log], "elan", out=tmp_path)
    text = out.read_text()
    broken = tmp_path / "broken.eaf"
    broken.write_text(
        text.replace('LINGUISTIC_TYPE_REF="yolo-interval"', 'LINGUISTIC_TYPE_REF="x"', 1)
    )
    assert any("LINGUISTIC_TYPE_REF" in p for p in check_eaf(broken))
    broken.write_text(text.replace('TIME_SLOT_ID="ts2"', 'TIME_SLOT_ID="ts3"', 1))
    assert any("duplicate" in p for p in check_eaf(broken))
    broken.write_text(text.replace('"lastUsedAnnotation">', '"lastUsedAnnotation">1', 1))
    assert any("lastUsedAnnotation" in p for p in check_eaf(broken))


def test_sync_marks_give_offset_and_drift(log: Path) -> None:
    session = load_session(log)
    starts = [iv.onset for iv in session.tier("sync") if iv.detail["flash"] == 1]
    sync = VideoSync.from_marks(session, 10.0, 10.0 + (starts[1] - starts[0]) * 1.001)
    assert sync(starts[0]) == pytest.approx(10.0)
    assert sync.scale == pytest.approx(1.001)


def test_sync_marks_warn_beyond_half_a_percent_and_refuse_impossible_marks(
    log: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    session = load_session(log)
    starts = [iv.onset for iv in session.tier("sync") if iv.detail["flash"] == 1]
    span = starts[1] - starts[0]
    said: list[str] = []
    VideoSync.from_marks(session, 12.48, 12.48 + span * 1.004, warn=said.append)
    assert said == []  # 0.4 %: within the limit
    VideoSync.from_marks(session, 12.48, 12.48 + span * 1.017, warn=said.append)
    (message,) = said
    assert "clock scale of 1.0170 (+1.70 %), beyond ±0.5%" in message
    with pytest.raises(ExportError, match="a video time cannot be negative"):
        VideoSync.from_marks(session, -1.0, span)
    with pytest.raises(ExportError, match=r"after the end of the video \(100 s long\)"):
        VideoSync.from_marks(session, 12.48, 12.48 + span, video_length=100.0)
    # the command line: the warning on stderr, the export still written
    end = f"{12.48 + span * 1.017:.3f}"
    argv = ["export", str(log), "--to", "csv", "--out", str(tmp_path), "--sync-marks", "12.48"]
    assert main([*argv, end]) == 0
    assert "beyond ±0.5%" in capsys.readouterr().err
    with pytest.raises(SystemExit) as refused:  # refused as the option is read
        main([*argv[:-1], "-3", end, "--force"])
    assert refused.value.code != 0
    assert "--sync-marks: must be a time in the video in seconds from 0" in capsys.readouterr().err


def test_exports_do_not_replace_files(log: Path, tmp_path: Path) -> None:
    (out,) = export_logs([log], "csv", out=tmp_path)
    out.write_text("coder's edits")
    with pytest.raises(ExportError):
        export_logs([log], "csv", out=tmp_path)
    assert out.read_text() == "coder's edits"
    export_logs([log], "csv", out=tmp_path, force=True)
    assert out.read_text() != "coder's edits"


def test_export_command(log: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # --to boris is the project file (BORIS imports no .tsv table: see test_research_audit)
    assert main(["export", str(log), "--to", "boris", "--out", str(tmp_path)]) == 0
    assert capsys.readouterr().out.strip().endswith(".boris")
    assert main(["export", str(log), "--to", "boris", "--out", str(tmp_path)]) == 1


def test_a_negative_offset_drops_what_ended_before_the_video_and_says_so(
    log: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The video started 30 s into the session: what was over by then is not in it."""
    import json

    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    from pympi.Elan import Eaf

    from yolo_robot.research.boris import observation_intervals

    session = load_session(log)
    gone = [iv for iv in session.intervals if (iv.onset if iv.duration <= 0 else iv.end) < 30.0]
    kept = [iv for iv in session.intervals if iv not in gone]
    assert gone and kept
    (eaf,) = export_logs([log], "elan", out=tmp_path, offset=-30.0)
    warning = capsys.readouterr().err
    assert f"{len(gone)} annotation(s) ended before the video started" in warning
    doc = Eaf(str(eaf))
    aligned = [
        a
        for t in doc.get_tier_names()
        if not doc.tiers[t][1]  # not a symbolic (label) tier
        for a in doc.get_annotation_data_for_tier(t)
    ]
    assert len(aligned) == len(kept)  # one annotation per interval still in the video
    straddling = [iv for iv in kept if iv.onset < 30.0]  # going on when the video started
    assert min(a[0] for a in aligned) >= 0
    assert sum(a[0] == 0 for a in aligned) == len(straddling)
    (boris,) = export_logs([log], "boris", out=tmp_path, offset=-30.0)
    assert "ended before the video started" in capsys.readouterr().err
    (obs,) = json.loads(boris.read_text(encoding="utf-8"))["observations"].values()
    spans = observation_intervals(obs)
    assert min(start for *_, start, _ in spans) >= 0
    assert sum(start == 0 for *_, start, _ in spans) <= len(straddling)
    assert not [s for s in spans if s[4] - s[3] <= 0.003 and s[3] < 0.004]  # none squashed


#: A release at 2.0 s, a social answer 0.25 s later, then the attention call 30 s after the
#: release: only the answer has a latency (the report's latency_mean is 0.25 too).
_LATENCY_LOG = [
    {"seq": 0, "t": 0.0, "type": "session_start", "session_id": "abc", "participant_id": "P01"},
    {"seq": 1, "t": 1.0, "type": "touch_start"},
    {"seq": 2, "t": 2.0, "type": "touch_end", "duration": 1.0},
    {"seq": 3, "t": 2.25, "type": "behavior_start", "id": 1, "name": "wiggle", "role": "social"}
    | {"cause": 2, "trigger": "touch_end"},
    {"seq": 4, "t": 4.0, "type": "behavior_end", "id": 1, "outcome": "done"},
    {"seq": 5, "t": 32.0, "type": "behavior_start", "id": 2, "name": "call", "role": "attention"}
    | {"cause": 2, "trigger": "touch_end"},
    {"seq": 6, "t": 34.0, "type": "behavior_end", "id": 2, "outcome": "done"},
    {"seq": 7, "t": 35.0, "type": "session_end", "reason": "story_end"},
]


def test_latency_only_on_rows_that_answer_a_touch(tmp_path: Path) -> None:
    from yolo_robot.research.exports import write_bids, write_csv
    from yolo_robot.research.figures import SessionFigures
    from yolo_robot.research.model import session_from_records

    session = session_from_records(_LATENCY_LOG)
    with write_csv([session], tmp_path / "s.csv").open(encoding="utf-8") as f:
        csv_rows = {(r["tier"], r["role"]): r["latency"] for r in csv.DictReader(f)}
    assert csv_rows == {
        ("behaviour", "social"): "0.25",
        ("behaviour", "attention"): "",
        ("touch", ""): "",
    }
    tsv, _ = write_bids(session, tmp_path / "bids")
    with tsv.open(encoding="utf-8") as f:
        bids_rows = {r["role"]: r["latency"] for r in csv.DictReader(f, delimiter="\t")}
    assert bids_rows == {"social": "0.25", "attention": "n/a", "n/a": "n/a"}
    assert SessionFigures.of(session).as_dict()["latency_mean"] == 0.25
