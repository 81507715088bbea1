"""Study metadata in the panel: ``sim`` / ``run --panel`` options reach every session."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import pytest

from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.research.study import StudyInfo
from yolo_robot.web import server
from yolo_robot.web.controller import PanelController


def _wait_for(pred: Any, timeout: float = 10.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.02)
    raise AssertionError("timed out")


def test_every_panel_session_is_a_study_session(tmp_path: Path) -> None:
    study = StudyInfo("P07", "mirror", "E2", study_mode=True)
    c = PanelController("hello-world", seed=3, log_dir=tmp_path, study=study)
    try:
        assert c.config()["study"]["participant_id"] == "P07"
        for _ in range(2):
            c.start()
            # the start pattern of the sync flashes is logged before any touch
            _wait_for(lambda: any(r["type"] == "sync" for r in c.log_records()))
        assert c.running and c.snapshot()["status"] == "running"
    finally:
        c.shutdown()
    logs = sorted((tmp_path / "P07").glob("P07_*.jsonl"))
    assert len(logs) == 2  # one file per session, never replacing the previous one
    ids = set()
    for log in logs:
        records = list(read_log(log))
        head = records[0]
        assert head["type"] == "session_start" and head["app"] == "web-panel"
        assert (head["participant_id"], head["condition"], head["experimenter"]) == (
            "P07",
            "mirror",
            "E2",
        )
        assert head["study_mode"] is True and head["sync"] is True
        assert log.stem.endswith(head["session_id"])
        ids.add(head["session_id"])
        assert [r["which"] for r in records if r["type"] == "sync"][:1] == ["start"]
    assert len(ids) == 2
    assert c.log_records()[0]["session_id"] in ids


def test_panel_without_study_keeps_its_old_header(tmp_path: Path) -> None:
    c = PanelController("hello-world", seed=3, log_dir=tmp_path)
    c.start()
    try:
        _wait_for(lambda: bool(c.log_records()))
    finally:
        c.shutdown()
    head = c.log_records()[0]
    assert "participant_id" not in head and head["app"] == "web-panel"
    assert c.config()["study"] is None
    assert not [r for r in c.log_records() if r["type"] == "sync"]


@pytest.mark.parametrize("command", [["sim"], ["run", "--body", "sim", "--panel"]])
def test_panel_commands_take_the_study_options(
    command: list[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)  # a participant's logs go to ./logs/<participant>/
    served: list[PanelController] = []

    def fake_serve(controller: PanelController, **kw: Any) -> int:
        served.append(controller)
        controller.shutdown()
        return 0

    monkeypatch.setattr(server, "serve_panel", fake_serve)
    base = [*command, "--no-browser", "--port", "0", "-c", "hello-world"]
    study = ["--participant", "P09", "--condition", "contrast-first", "--experimenter", "E1"]
    assert main([*base, *study, "--no-sync"]) == 0
    (c,) = served
    assert c.study == StudyInfo("P09", "contrast-first", "E1", study_mode=False, sync=False)
    assert c.log_records()[0]["participant_id"] == "P09"
    (log,) = (tmp_path / "logs" / "P09").glob("P09_*.jsonl")
    assert next(read_log(log))["condition"] == "contrast-first"
    # a participant id that may be a name is refused before anything is served
    assert main([*base, "--participant", "Emma"]) == 1
    assert "may be a name" in capsys.readouterr().err
    assert len(served) == 1


def test_the_page_sets_validated_codes_for_the_next_sessions(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from starlette.testclient import TestClient

    from tests.web.web_support import BASE, WS_URL
    from yolo_robot.web.app import create_app

    monkeypatch.chdir(tmp_path)
    study = StudyInfo(experimenter="E4", sync=False)
    c = PanelController("hello-world", seed=3, study=study)
    c.start()
    try:
        with (
            TestClient(create_app(c), base_url=BASE) as client,
            client.websocket_connect(WS_URL) as ws,
        ):

            def ask(**msg: Any) -> dict[str, Any]:
                ws.send_json({"type": "study", **msg})
                while (reply := ws.receive_json())["type"] not in ("ok", "error"):
                    pass
                return reply

            bad = ask(participant="Emma", condition="")
            assert bad["type"] == "error" and "may be a name" in bad["message"]
            assert c.study == study  # nothing changed
            assert ask(participant="P 07", condition="")["type"] == "error"
            dashed = ask(participant="P-07", condition="")  # would share sub-P07 with P07
            assert dashed["type"] == "error" and "not a BIDS label" in dashed["message"]
            assert ask(participant="P12", condition="mirror-first")["type"] == "ok"
            assert c.study == StudyInfo("P12", "mirror-first", "E4", sync=False)
            assert client.get("/api/config").json()["study"]["participant_id"] == "P12"
            _wait_for(lambda: bool(c.log_records()))
            head = c.log_records()[0]
            assert (head["participant_id"], head["condition"], head["experimenter"]) == (
                "P12",
                "mirror-first",
                "E4",
            )
            assert ask(participant="", condition="")["type"] == "ok"  # back to anonymous
            assert c.study == StudyInfo(None, None, "E4", sync=False)
    finally:
        c.shutdown()
    # the session with a participant code was logged under logs/P12/
    (log,) = (tmp_path / "logs" / "P12").glob("P12_*.jsonl")
    assert next(read_log(log))["condition"] == "mirror-first"


def test_study_mode_keeps_needing_a_participant(tmp_path: Path) -> None:
    from yolo_robot.web.controller import PanelError

    c = PanelController("hello-world", log_dir=tmp_path, study=StudyInfo("P01", study_mode=True))
    with pytest.raises(PanelError, match="needs a participant"):
        c.set_study("", "c1")
    assert c.study is not None and c.study.participant_id == "P01"
