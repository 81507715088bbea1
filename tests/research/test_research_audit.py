"""One study (3 participants x 2 conditions) exported, and every export read back with the
tool its users use: pandas for the CSV, the bids-validator package for the BIDS dataset,
pympi-ling for ELAN, BORIS's own checks (ported from its source) for the project."""

from __future__ import annotations

import hashlib
import json
import os
import re
import stat
import xml.etree.ElementTree as ET
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pytest

from yolo_robot.apps.cli import main
from yolo_robot.clock import VirtualClock
from yolo_robot.log import read_log
from yolo_robot.research.boris import boris_open_checks, check_boris_project
from yolo_robot.research.elan import check_eaf
from yolo_robot.research.exports import CSV_COLUMNS, ExportError, export_logs
from yolo_robot.research.figures import Summary, t95

pd = pytest.importorskip("pandas", reason="pip install 'yolo-robot[research]'")

PARTICIPANTS = ("P01", "P02", "P03")
CONDITIONS = {"lively": "exuberant", "calm": "aloof"}
SCENARIOS = {"P01": "football", "P02": "taps", "P03": "football"}
#: The study file of the audit (the example one): study metadata, each child's consent,
#: assent and age.
STUDY_FILE = Path(__file__).parents[2] / "examples" / "study.toml"


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """Six study sessions through the command line, as an experimenter runs them."""
    folder = tmp_path_factory.mktemp("study")
    study_file = STUDY_FILE
    seed = 30
    for pid in PARTICIPANTS:
        for condition, character in CONDITIONS.items():
            seed += 1
            argv = ["simulate", "-q", "-c", character, "--scenario", SCENARIOS[pid]]
            argv += ["--seed", str(seed), "--participant", pid, "--condition", condition]
            argv += ["--experimenter", "E1", "--study-mode", "--log-dir", str(folder)]
            argv += ["--study", str(study_file)]
            assert main(argv) == 0
    logs = sorted(folder.rglob("*.jsonl"))
    assert len(logs) == 6
    return logs


def _headers(logs: list[Path]) -> dict[str, dict[str, Any]]:
    return {h["session_id"]: h for h in (next(iter(read_log(p))) for p in logs)}


def test_combined_csv_read_back_with_pandas(study: list[Path], tmp_path: Path) -> None:
    out = tmp_path / "study.csv"
    assert main(["export", *map(str, study), "--to", "csv", "--combined", "--out", str(out)]) == 0
    df = pd.read_csv(out, dtype={"participant": str, "session": str, "seed": str})
    assert tuple(df.columns) == CSV_COLUMNS
    heads = _headers(study)
    assert set(df["session"]) == set(heads)
    for sid, h in heads.items():  # the set-up on every row of each session
        rows = df[df["session"] == sid]
        assert set(rows["participant"]) == {h["participant_id"]}
        assert set(rows["condition"]) == {h["condition"]}
        assert set(rows["experimenter"]) == {"E1"}
        assert set(rows["character"]) == {h["character"]}
        assert set(rows["character_sha256"]) == {h["character_sha256"]}
        assert set(rows["seed"]) == {str(h["seed"])}
        assert set(rows["assent"]) == {h["assent"]}  # the child's, from the study file
        assert set(rows["age"].astype(str)) == {str(h["age_years"] or h["age_band"])}
        records = list(read_log(next(p for p in study if sid in p.name)))
        assert (rows["tier"] == "touch").sum() == sum(r["type"] == "touch_end" for r in records)
    # no word for "nothing": empty cells, read by pandas as missing
    text = out.read_text()
    assert ",none," not in text and ",None," not in text
    # the phase on every row inside the story, touches included (the first touch, which
    # starts the story, comes before it: its phase is empty)
    story_start = df[df["tier"] == "phase"].groupby("session")["onset"].min()
    touches = df[df["tier"] == "touch"]
    inside = touches[touches["onset"] >= touches["session"].map(story_start)]
    assert len(inside) == len(touches) - 6
    assert set(inside["phase"]) == {"rising_action", "climax", "falling_action"}
    assert touches[touches["onset"] < touches["session"].map(story_start)]["phase"].isna().all()
    # the child's shape each creativity response answered, with confidence and window
    creative = df[df["role"] == "creativity"]
    assert len(creative) > 0 and creative["shape"].notna().all()
    assert creative["shape_confidence"].between(0, 1).all()
    assert set(creative["shape_window"]) <= {"held", "release", "gesture"}
    mirror = creative[creative["technique"] == "mirror"]
    assert (mirror["shape"] == mirror["answered_with"]).all()


def test_session_ids_of_digits_stay_text(tmp_path: Path) -> None:
    import random

    from tests.research.research_helpers import StubRecognizer
    from yolo_robot.body.sim import SimBody, SimWorld
    from yolo_robot.characters import find_character
    from yolo_robot.log import SessionLog
    from yolo_robot.scenario import find_scenario
    from yolo_robot.session import Session

    sc = find_scenario("taps")
    log = SessionLog(tmp_path / "digits.jsonl")
    Session(
        clock=VirtualClock(),
        character=find_character("hello-world"),
        body=SimBody(SimWorld(sc.child_actions(random.Random(1)))),
        recognizer=StubRecognizer(),
        seed=1,
        log=log,
        max_seconds=200,
        session_id="000123456789",
        metadata={"participant_id": "P09"},
    ).run()
    (out,) = export_logs([tmp_path / "digits.jsonl"], "csv", out=tmp_path)
    df = pd.read_csv(out, dtype={"participant": str, "session": str})
    assert set(df["session"]) == {"000123456789"}


def test_bids_dataset_passes_the_bids_validator(study: list[Path], tmp_path: Path) -> None:
    pytest.importorskip("bids_validator", reason="pip install 'yolo-robot[research]'")
    from bids_validator import BIDSValidator

    root = tmp_path / "bids"
    assert main(["export", *map(str, study), "--to", "bids", "--out", str(root)]) == 0
    files = sorted(p for p in root.rglob("*") if p.is_file())
    validator = BIDSValidator()
    assert [p for p in files if not validator.is_bids("/" + p.relative_to(root).as_posix())] == []
    desc = json.loads((root / "dataset_description.json").read_text())
    assert desc["BIDSVersion"] and desc["DatasetType"] == "raw"
    assert desc["Name"] == "YOLO audit study" and desc["License"] == "CC0"
    assert desc["Authors"] == ["A. Researcher", "B. Reviewer"]
    assert desc["EthicsApprovals"] == ["Ethics board of the audit, ref. 2026-01"]
    parts = pd.read_csv(root / "participants.tsv", sep="\t", dtype=str, na_values="n/a")
    assert list(parts["participant_id"]) == [f"sub-{p}" for p in PARTICIPANTS]
    assert list(parts["age"].fillna("")) == ["7", "", "9"]
    assert list(parts["age_band"].fillna("")) == ["", "5-6", ""]
    assert list(parts["assent"]) == ["yes", "not-asked", "yes"]
    assert list(parts["consent_date"]) == ["2026-05-01", "2026-05-02", "2026-05-03"]
    assert set(json.loads((root / "participants.json").read_text())) == set(parts.columns)
    heads = _headers(study)
    events = sorted(root.glob("sub-*/ses-*/beh/*_events.tsv"))
    assert len(events) == 6
    labels = {}  # (sub, ses label) -> the log's session id, from each sessions.tsv
    for pid in PARTICIPANTS:
        table = pd.read_csv(root / f"sub-{pid}" / f"sub-{pid}_sessions.tsv", sep="\t", dtype=str)
        # ordinal labels in the order the sessions started, the log's id beside each
        assert list(table["session_id"]) == ["ses-01", "ses-02"]
        started = [heads[i]["started_at"] for i in table["yolo_session_id"]]
        assert started == sorted(started)
        for _, row in table.iterrows():
            labels[(pid, row["session_id"][4:])] = row["yolo_session_id"]
            utc = datetime.fromisoformat(heads[row["yolo_session_id"]]["started_at"])
            assert row["acq_time"] == utc.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")
    for tsv in events:
        sub, ses = tsv.parts[-4][4:], tsv.parts[-3][4:]
        h = heads[labels[(sub, ses)]]
        assert h["participant_id"] == sub
        df = pd.read_csv(tsv, sep="\t", na_values="n/a", keep_default_na=False)
        assert list(df.columns[:3]) == ["onset", "duration", "trial_type"]
        assert df["onset"].is_monotonic_increasing
        assert "" not in tsv.read_text().split("\t")  # BIDS: n/a, never an empty cell
        side = json.loads(tsv.with_suffix(".json").read_text())
        assert set(df.columns) - {"onset", "duration"} <= set(side)
        setup = side["YoloSetup"]
        assert setup["character_sha256"] == h["character_sha256"]
        assert setup["seed"] == str(h["seed"]) and setup["experimenter"] == "E1"
        assert setup["condition"] == h["condition"]
        creative = df[df["role"] == "creativity"]
        assert creative["shape"].notna().all() and creative["shape_confidence"].notna().all()
    for pid in PARTICIPANTS:  # each participant's sessions table: condition per session
        table = pd.read_csv(root / f"sub-{pid}" / f"sub-{pid}_sessions.tsv", sep="\t")
        assert sorted(table["condition"]) == sorted(CONDITIONS)
    # a code that is not a BIDS label is refused, and nothing is written
    with pytest.raises(ExportError, match="BIDS label"):
        from yolo_robot.research.exports import bids_label

        bids_label("P-07")


def bids_validator(root: Path) -> dict[str, Any]:
    """The official validator's (npm bids-validator 1.x) JSON report on ``root``."""
    import shutil
    import subprocess

    tool = Path(__file__).parents[2] / "node_modules" / ".bin" / "bids-validator"
    if shutil.which("node") is None or not tool.exists():
        pytest.skip("needs node and the npm bids-validator: run `npm ci` in the repository")
    done = subprocess.run(
        [str(tool), str(root), "--json"], check=False, capture_output=True, text=True, timeout=300
    )
    report: dict[str, Any] = json.loads(done.stdout)
    return report


def test_bids_dataset_has_no_error_under_the_official_validator(
    study: list[Path], tmp_path: Path
) -> None:
    root = tmp_path / "bids"
    assert main(["export", *map(str, study), "--to", "bids", "--out", str(root)]) == 0
    issues = bids_validator(root)["issues"]
    assert [(e["key"], e["files"][:1]) for e in issues["errors"]] == []
    # the warnings that remain are the ones docs/study.md lists, with why
    documented = Path(__file__).parents[2].joinpath("docs", "study.md").read_text()
    for w in issues["warnings"]:
        assert f"`{w['key']}`" in documented
    # adding a session later keeps the labels and numbers it after them
    again = export_logs(study[:1], "bids", out=root, force=True)
    assert sorted(p.name for p in root.glob("sub-P01/ses-*")) == ["ses-01", "ses-02"]
    assert any(p.name.endswith("_sessions.tsv") for p in again)


def test_elan_read_back_with_pympi(study: list[Path], tmp_path: Path) -> None:
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    from pympi.Elan import Eaf

    written = export_logs(study, "elan", out=tmp_path)
    heads = _headers(study)
    for eaf_path, log in zip(written, study, strict=True):
        assert check_eaf(eaf_path) == []
        root = ET.parse(eaf_path).getroot()
        values = [int(ts.get("TIME_VALUE") or 0) for ts in root.iter("TIME_SLOT")]
        ids = [ts.get("TIME_SLOT_ID") for ts in root.iter("TIME_SLOT")]
        assert values == sorted(values) and ids == [f"ts{i}" for i in range(1, len(ids) + 1)]
        aids = [a.get("ANNOTATION_ID") for a in root.iter() if a.get("ANNOTATION_ID")]
        eaf = Eaf(str(eaf_path))
        props = dict(eaf.properties)
        assert int(props["lastUsedAnnotation"]) == len(aids) == max(int(a[1:]) for a in aids)
        h = next(iter(read_log(log)))
        assert h["session_id"] in heads
        assert props["yolo:character_sha256"] == h["character_sha256"]
        assert props["yolo:experimenter"] == "E1" and props["yolo:seed"] == str(h["seed"])
        assert props["yolo:condition"] == h["condition"]
        refs = sorted(eaf.get_ref_annotation_data_for_tier("robot answered shape"))
        answered = [value for _, _, value, _ in refs]
        creative = [
            r for r in read_log(log) if r["type"] == "behavior_start" and r["role"] == "creativity"
        ]
        assert [a.split(" ")[0] for a in answered] == [r["shape"] for r in creative]
        assert all("confidence" in a for a in answered)


def test_boris_project_passes_borises_own_checks(study: list[Path], tmp_path: Path) -> None:
    heads = _headers(study)
    for log in study:
        (out,) = export_logs([log], "boris", out=tmp_path)
        assert check_boris_project(out) == []
        doc = json.loads(out.read_text())
        assert boris_open_checks(doc) == []
        (obs,) = doc["observations"].values()
        h = heads[obs["independent_variables"]["session"]]
        iv = obs["independent_variables"]
        assert iv["character_sha256"] == h["character_sha256"] and iv["experimenter"] == "E1"
        assert iv["seed"] == str(h["seed"]) and iv["condition"] == h["condition"]
        labels = {v["label"] for v in doc["independent_variables"].values()}
        assert set(iv) == labels


def test_boris_media_info_left_for_boris_or_measured_by_ffprobe(
    study: list[Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    video = tmp_path / "P01-s1.mp4"
    video.write_bytes(b"\0")
    monkeypatch.setenv("PATH", str(tmp_path / "nowhere"))
    (out,) = export_logs(study[:1], "boris", out=tmp_path / "a", video=video)
    (obs,) = json.loads(out.read_text())["observations"].values()
    assert "media_info" not in obs  # BORIS's open_project_json measures it on open
    assert check_boris_project(out) == []
    # with ffprobe on the PATH, its answer fills media_info as BORIS keeps it
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    fake = bin_dir / "ffprobe"
    answer = {
        "streams": [{"codec_type": "video", "avg_frame_rate": "30000/1001"}],
        "format": {"duration": "571.950000"},
    }
    fake.write_text(f"#!/bin/sh\necho '{json.dumps(answer)}'\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("PATH", str(bin_dir) + os.pathsep + os.environ["PATH"])
    (out,) = export_logs(study[:1], "boris", out=tmp_path / "b", video=video)
    (obs,) = json.loads(out.read_text())["observations"].values()
    path = str(video.resolve())
    assert obs["media_info"]["length"] == {path: 571.95}
    assert obs["media_info"]["fps"] == {path: 29.97}
    assert obs["media_info"]["hasVideo"] == {path: True}
    assert obs["media_info"]["hasAudio"] == {path: False}
    assert boris_open_checks(json.loads(out.read_text())) == []


def test_borises_checks_catch_what_boris_reports(study: list[Path], tmp_path: Path) -> None:
    (out,) = export_logs(study[:1], "boris", out=tmp_path)
    doc = json.loads(out.read_text())
    (obs,) = doc["observations"].values()
    first_touch = next(e for e in obs["events"] if e[2] == "touch")
    obs["events"].remove(first_touch)
    obs["events"].append([1.0, "ghost", "dance", "", ""])
    obs["independent_variables"]["mood"] = "x"
    problems = boris_open_checks(doc)
    assert any("touch" in p and "not PAIRED" in p for p in problems)
    assert any("dance" in p for p in problems)
    assert any("ghost" in p for p in problems)
    assert any("mood" in p for p in problems)


def test_report_aggregates_participants_then_conditions(study: list[Path], tmp_path: Path) -> None:
    assert main(["report", *map(str, study), "--out", str(tmp_path)]) == 0
    figures = json.loads((tmp_path / "figures.json").read_text())
    cells = figures["participants"]
    assert sorted((c["condition"], c["participant"]) for c in cells) == sorted(
        (c, p) for c in CONDITIONS for p in PARTICIPANTS
    )
    for condition in CONDITIONS:
        touches = [c["touches"] for c in cells if c["condition"] == condition]
        want = Summary.of(touches).as_dict()
        got = figures["condition_summaries"][condition]["touches"]
        assert got == want and got["n"] == 3
    page = (tmp_path / "report.html").read_text()
    assert "Responses by phase and technique" in page and "95 %" in page
    assert page.count("The child's movement") == 6


def test_t_quantiles_match_scipy() -> None:
    stats = pytest.importorskip("scipy.stats", reason="pip install 'yolo-robot[train]'")
    for df in (1, 2, 3, 5, 10, 20, 30):
        assert t95(df) == pytest.approx(float(stats.t.ppf(0.975, df)), abs=1e-3)
    s = Summary.of([1.0, 2.0, 4.0])
    assert s.mean == pytest.approx(2.333, abs=1e-3) and s.sd == pytest.approx(1.528, abs=1e-3)
    assert s.ci_low == pytest.approx(2.3333 - 4.303 * 1.5275 / 3**0.5, abs=1e-2)


#: What a calendar date or clock time looks like in any file we write.
_WHEN = re.compile(r"\d{4}-\d{2}-\d{2}|\d{8}-\d{6}|\b\d{1,2}:\d{2}(:\d{2})?\b|\d{4}/\d{2}/\d{2}")


def _hashes(folder: Path) -> dict[Path, str]:
    return {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in folder.rglob("*") if p.is_file()}


def test_the_shared_copy_holds_no_date_or_time_and_the_originals_are_untouched(
    study: list[Path], tmp_path: Path
) -> None:
    originals = study[0].parents[1]
    assert export_logs(study, "csv", combined=True, out=tmp_path / "exports" / "all.csv")
    before = _hashes(originals)
    shared = tmp_path / "shared"
    assert main(["share", *map(str, study), "--out", str(shared)]) == 0
    assert _hashes(originals) == before  # byte-identical, nothing added beside them
    files = sorted(p for p in shared.rglob("*") if p.is_file())
    assert len(files) == 6 + 1 + 1 + 4 + 3 * 2 + 6 * 2  # logs, CSV, SHARING.md, BIDS
    heads = _headers(study)
    days = {h["started_at"][:10] for h in heads.values()} | {"2026-05-01", "20260501"}
    for p in files:
        text = p.read_text(encoding="utf-8")
        found = _WHEN.search(text) or _WHEN.search(p.name)
        assert found is None, (p, found and text[max(0, found.start() - 40) : found.end() + 20])
        assert not any(d in text or d.replace("-", "") in text for d in days), p
        for sid in heads:  # the original session ids are gone too
            assert sid not in text and sid not in p.name, (p, sid)
    shared_logs = sorted((shared / "logs").rglob("*.jsonl"))
    for log in shared_logs:
        records = list(read_log(log))
        assert all("wall" not in r for r in records)
        head = records[0]
        assert "started_at" not in head and "consent_date" not in head
        assert head["experimenter"] == "X1" and head["guardian_consent"] == "yes"
        assert "ethics_approval" not in head["study"] and head["study"]["authors"]
    # each participant's sessions in the order they started
    for pid in PARTICIPANTS:
        order = sorted(
            (h["started_at"], h["condition"]) for h in heads.values() if h["participant_id"] == pid
        )
        copies = [next(read_log(shared / "logs" / pid / f"{pid}_s0{i}.jsonl")) for i in (1, 2)]
        assert [c["condition"] for c in copies] == [c for _, c in order]
        assert [c["session_index"] for c in copies] == [1, 2]
    # the copy's BIDS dataset is still valid (acq_time n/a), and a copy re-runs
    assert "n/a" in (shared / "bids" / "sub-P01" / "sub-P01_sessions.tsv").read_text()
    from yolo_robot.research.rerun import rerun_log

    assert rerun_log(shared_logs[0]).differences == []
    sharing = (shared / "SHARING.md").read_text(encoding="utf-8")
    assert "No calendar date or clock time" in sharing and "`X1`" in sharing
    # the logs of a study are not world-readable: 0600 without a log group
    assert {stat.S_IMODE(p.stat().st_mode) for p in [*study, *shared_logs]} == {0o600}


def test_logs_are_0640_for_the_log_group(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import grp

    from yolo_robot.errors import LogWriteError
    from yolo_robot.log import LOG_GROUP_ENV, SessionLog

    group = grp.getgrgid(os.getgid()).gr_name
    monkeypatch.setenv(LOG_GROUP_ENV, group)
    log = SessionLog(tmp_path / "g.jsonl")
    log.open()
    log.close()
    st = (tmp_path / "g.jsonl").stat()
    assert (stat.S_IMODE(st.st_mode), st.st_gid) == (0o640, os.getgid())
    monkeypatch.setenv(LOG_GROUP_ENV, "no-such-group-here")
    with pytest.raises(LogWriteError, match="log group 'no-such-group-here'"):
        SessionLog(tmp_path / "h.jsonl").open()
    assert not (tmp_path / "h.jsonl").exists()
