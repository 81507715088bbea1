"""Study metadata in the panel: ``sim`` / ``run --panel`` options reach every session."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.research.research_helpers import CONSENT
from tests.web.stepping import settle
from yolo_robot.apps.cli import main
from yolo_robot.clock import ManualTime
from yolo_robot.log import read_log
from yolo_robot.research.study import StudyInfo
from yolo_robot.web import server
from yolo_robot.web.controller import PanelController
from yolo_robot.web.panel import StudyCodes


def test_every_panel_session_is_a_study_session(tmp_path: Path, wall: ManualTime) -> None:
    study = StudyInfo("P07", "mirror", "E2", study_mode=True, consent_date=CONSENT)
    c = PanelController("hello-world", seed=3, log_dir=tmp_path, study=study, wall=wall)
    try:
        assert c.config()["study"]["participant_id"] == "P07"
        for _ in range(2):
            c.start()
            settle(c)  # the first tick: the start pattern of the sync flashes is logged
            assert any(r["type"] == "sync" for r in c.log_records())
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


def test_panel_without_study_keeps_its_old_header(tmp_path: Path, wall: ManualTime) -> None:
    c = PanelController("hello-world", seed=3, log_dir=tmp_path, wall=wall)
    c.start()
    try:
        settle(c)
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
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, wall: ManualTime
) -> None:
    from starlette.testclient import TestClient

    from tests.web.web_support import BASE, WS_URL
    from yolo_robot.web.app import create_app

    monkeypatch.chdir(tmp_path)
    study = StudyInfo(experimenter="E4", sync=False)
    c = PanelController("hello-world", seed=3, study=study, wall=wall)
    c.start()
    try:
        with (
            TestClient(create_app(c), base_url=BASE) as client,
            client.websocket_connect(WS_URL) as ws,
        ):

            def ask(**msg: Any) -> dict[str, Any]:
                blank = {"consent_date": "", "assent": "", "age": ""}
                ws.send_json({"type": "study", **blank, **msg})
                while (reply := ws.receive_json())["type"] not in ("ok", "error"):
                    pass
                return reply

            for name in ("Emma", "Emma7"):  # the default pattern: capital letters, digits
                bad = ask(participant=name, condition="")
                assert bad["type"] == "error" and "may be a name" in bad["message"]
            assert c.study == study  # nothing changed
            assert ask(participant="P 07", condition="")["type"] == "error"
            dashed = ask(participant="P-07", condition="")  # would share sub-P07 with P07
            assert dashed["type"] == "error" and "participant-code pattern" in dashed["message"]
            bad_age = ask(participant="P12", condition="", age="6 years")
            assert bad_age["type"] == "error" and "whole years (7) or a band" in bad_age["message"]
            done = ask(
                participant="P12",
                condition="mirror-first",
                consent_date="2026-05-01",
                assent="not-asked",
                age="6-8",
            )
            assert done["type"] == "ok"
            assert c.study == StudyInfo(
                "P12",
                "mirror-first",
                "E4",
                sync=False,
                consent_date="2026-05-01",
                assent="not-asked",
                age="6-8",
            )
            assert client.get("/api/config").json()["study"]["participant_id"] == "P12"
            settle(c)
            head = c.log_records()[0]
            assert (head["participant_id"], head["condition"], head["experimenter"]) == (
                "P12",
                "mirror-first",
                "E4",
            )
            assert (head["guardian_consent"], head["consent_date"]) == ("yes", "2026-05-01")
            assert (head["assent"], head["age_years"], head["age_band"]) == (
                "not-asked",
                None,
                "6-8",
            )
            assert ask(participant="", condition="")["type"] == "ok"  # back to anonymous
            assert c.study == StudyInfo(None, None, "E4", sync=False)
    finally:
        c.shutdown()
    # the session with a participant code was logged under logs/P12/
    (log,) = (tmp_path / "logs" / "P12").glob("P12_*.jsonl")
    assert next(read_log(log))["condition"] == "mirror-first"


def test_study_mode_keeps_needing_a_participant_and_consent(tmp_path: Path) -> None:
    from yolo_robot.errors import PanelError

    c = PanelController(
        "hello-world",
        log_dir=tmp_path,
        study=StudyInfo("P01", study_mode=True, consent_date=CONSENT),
    )
    with pytest.raises(PanelError, match="needs a participant"):
        c.set_study(StudyCodes("", "c1"))
    assert c.study is not None and c.study.participant_id == "P01"
    # the next child needs its own guardian's consent, and its assent if asked
    with pytest.raises(PanelError, match="needs the guardian's consent recorded for P02"):
        c.set_study(StudyCodes("P02", "c1"))
    with pytest.raises(PanelError, match="did not assent"):
        c.set_study(StudyCodes("P02", "c1", CONSENT, "no"))
    assert c.study is not None and c.study.participant_id == "P01"
    c.set_study(StudyCodes("P02", "c1", CONSENT, "yes", "8"))
    assert (c.study.participant_id, c.study.consent_date, c.study.age) == ("P02", CONSENT, "8")
    c.shutdown()
