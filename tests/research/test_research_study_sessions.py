"""Study options reach every way of starting a session: ``run --body sim``, the panel."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.research.research_helpers import CONSENT_ARGS
from yolo_robot.apps.cli import main
from yolo_robot.log import read_log


def test_run_on_the_simulator_keeps_the_study_options(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(
        [
            "run",
            "--body",
            "sim",
            "--virtual-time",
            "--character",
            "hello-world",
            "--seed",
            "4",
            "--quiet",
            "--log-dir",
            str(tmp_path),
            "--participant",
            "P07",
            "--condition",
            "mirror",
            "--experimenter",
            "E2",
            "--study-mode",
            *CONSENT_ARGS,
        ]
    )
    assert code == 0
    (log,) = (tmp_path / "P07").glob("P07_*.jsonl")
    assert str(log) in capsys.readouterr().out
    records = list(read_log(log))
    head = records[0]
    assert (head["participant_id"], head["condition"], head["experimenter"]) == (
        "P07",
        "mirror",
        "E2",
    )
    assert head["study_mode"] is True and head["sync"] is True
    assert log.stem.endswith(head["session_id"])
    assert [r["which"] for r in records if r["type"] == "sync"] == ["start", "end"]


def test_run_on_the_simulator_without_study_mode_still_logs_into_log_dir(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["run", "--body", "sim", "--virtual-time", "-c", "hello-world", "--seed", "5", "-q"]
    args.append("--no-sync")
    assert main([*args, "--log-dir", str(tmp_path), "--condition", "c1"]) == 0
    (log,) = tmp_path.glob("*-hello-world-seed5.jsonl")
    records = list(read_log(log))
    assert records[0]["condition"] == "c1" and records[0]["participant_id"] is None
    assert not [r for r in records if r["type"] == "sync"]


def test_study_logs_fsync_every_event(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import os

    from yolo_robot import log as log_module

    synced: list[int] = []
    real = os.fsync

    def counting(fd: int) -> None:
        synced.append(fd)
        real(fd)

    monkeypatch.setattr(log_module.os, "fsync", counting)
    base = ["simulate", "-c", "hello-world", "-s", "taps", "--seed", "2", "-q"]
    assert main([*base, "--log", str(tmp_path / "plain.jsonl")]) == 0
    assert synced == []  # not a study: flushed only
    assert (
        main(
            [
                *base,
                "--log-dir",
                str(tmp_path),
                "--participant",
                "P03",
                "--study-mode",
                *CONSENT_ARGS,
            ]
        )
        == 0
    )
    (log,) = (tmp_path / "P03").glob("*.jsonl")
    n = len(list(read_log(log)))
    # one fsync per event, and one for the folder entry of the new file
    assert len(synced) == n + 1
    synced.clear()
    no = [
        "--participant",
        "P03",
        "--study-mode",
        *CONSENT_ARGS,
        *CONSENT_ARGS,
        "--no-fsync",
        "--log-dir",
        str(tmp_path),
    ]
    assert main([*base, *no]) == 0
    assert synced == []
    capsys.readouterr()
