"""Nothing lost in the panel (issue 24): every session it starts keeps its whole log, on
disk when the panel has a log folder, and the panel lists them for download."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from tests.web.stepping import run_for
from tests.web.web_support import BASE
from yolo_robot.clock import ManualTime
from yolo_robot.session import LOG_DIR_ENV, default_log_dir
from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController
from yolo_robot.web.panel import StudyCodes

MICKEY_LIKE = """
name = "Uploaded"
[general.hello]
blink = { kind = "instant", color = "yellow", seconds = 1.0 }
"""


def _touch(controller: PanelController, wall: ManualTime) -> None:
    """A held second and a release, in exact session time."""
    run_for(controller, wall, 0.1)
    controller.hold()
    run_for(controller, wall, 1.2)
    controller.release()
    run_for(controller, wall, 0.5)


def _records(data: bytes) -> list[dict[str, object]]:
    return [json.loads(line) for line in data.decode("utf-8").splitlines()]


def test_restart_switch_upload_and_codes_keep_every_log(tmp_path: Path) -> None:
    wall = ManualTime()
    c = PanelController("sunny", seed=5, wall=wall, log_dir=tmp_path)
    c.start()
    try:
        with TestClient(create_app(c), base_url=BASE) as client:
            _touch(c, wall)
            c.start()  # "Start new session"
            _touch(c, wall)
            c.choose_character("mickey")
            c.upload_character(MICKEY_LIKE, "mine.toml")
            c.set_study(StudyCodes("P07", ""))
            listed = client.get("/api/sessions").json()
            assert [s["character"] for s in listed] == [
                "Sunny",
                "Sunny",
                "Mickey",
                "Uploaded",
                "Uploaded",
            ]
            files = sorted(tmp_path.rglob("*.jsonl"))
            assert len(files) == 5  # never overwritten, though seed and second are the same
            first = listed[0]
            assert set(first) == {"id", "character", "started", "ended", "events", "download"}
            assert first["download"] == f"/api/sessions/{first['id']}/log"
            r = client.get(first["download"])
            assert r.status_code == 200
            assert r.headers["content-type"].startswith("application/x-ndjson")
            on_disk = next(f for f in files if first["id"] in f.read_text())
            assert r.content == on_disk.read_bytes()  # the complete log, as written
            records = _records(r.content)
            assert records[0]["type"] == "session_start"
            assert records[-1] == {**records[-1], "type": "session_end", "reason": "restart"}
            assert first["events"] == len(records) and first["ended"] == records[-1]["wall"]
            assert any(x["type"] == "touch_end" for x in records)
            # the running session is listed too, still open
            assert listed[-1]["ended"] is None
            assert client.get(listed[-1]["download"]).status_code == 200
            assert client.get("/api/sessions/nope/log").status_code == 404
    finally:
        c.shutdown()


def test_without_a_log_folder_past_sessions_are_still_served(wall: ManualTime) -> None:
    c = PanelController("sunny", seed=5, wall=wall)
    c.start()
    try:
        _touch(c, wall)
        c.start()
        first = c.sessions()[0]
        _, data = c.session_log(first["id"])
        records = _records(data)
        assert records[-1]["type"] == "session_end" and len(records) == first["events"]
    finally:
        c.shutdown()


def test_the_session_list_needs_the_token_beyond_loopback(controller: PanelController) -> None:
    app = create_app(controller, token="s3cret", allowed_hosts=None)
    with TestClient(app, base_url="http://192.0.2.1") as client:
        assert client.get("/api/sessions").status_code == 403
        listed = client.get("/api/sessions?token=s3cret").json()
        assert client.get(listed[0]["download"]).status_code == 403
        assert client.get(listed[0]["download"] + "?token=s3cret").status_code == 200


def test_the_default_log_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    assert default_log_dir({LOG_DIR_ENV: str(tmp_path)}) == tmp_path
    checkout = Path(__file__).resolve().parents[2]
    if (checkout / ".git").exists():  # this test runs in a checkout: its git-ignored logs/
        assert default_log_dir({}) == checkout / "logs"
        assert "/logs/" in (checkout / ".gitignore").read_text().split()
    import yolo_robot.session as session_module

    monkeypatch.setattr(session_module, "__file__", str(tmp_path / "site" / "x" / "session.py"))
    assert default_log_dir({"XDG_DATA_HOME": "/d"}) == Path("/d/yolo-robot/logs")
    assert default_log_dir({}) == Path.home() / ".local/share/yolo-robot/logs"


def test_every_event_the_page_gets_carries_its_plain_line(tmp_path: Path) -> None:
    """The page shows ``words`` outside the researcher view: short lines, never arrays, and
    ``None`` for the log's noise (``path``); live and replayed alike."""
    from yolo_robot import simulate
    from yolo_robot.characters import find_character
    from yolo_robot.log import read_log
    from yolo_robot.shapes import load_recognizer
    from yolo_robot.web.replay import ReplayController

    wall = ManualTime()
    c = PanelController("sunny", seed=5, wall=wall, recognizer=load_recognizer())
    c.start()
    try:
        run_for(c, wall, 0.1)
        c.hold()
        for i in range(40):
            c.move(30.0, 60.0 if i % 6 < 3 else -60.0)
            run_for(c, wall, 0.06)
        c.release()
        run_for(c, wall, 3.0)
        live, _ = c.events_since(0, limit=10_000)
    finally:
        c.shutdown()
    path = tmp_path / "s.jsonl"
    simulate(find_character("sunny"), "football", seed=2, log=str(path))
    replay = ReplayController(read_log(path), speed=1.0)
    replay.publish_at(replay.feed.end_time)
    replayed, _ = replay.events_since(0, limit=100_000)
    for events in (live, replayed):
        assert all("words" in e and "text" in e for e in events)
        paths = [e for e in events if e["type"] == "path"]
        assert paths and all(e["words"] is None for e in paths)
        said = [e["words"] for e in events if e["words"] is not None]
        assert "You picked YOLO up" in said
        assert all(len(w) <= 160 and "[" not in w for w in said)
    assert any(str(w).startswith("You drew ") for w in (e["words"] for e in live))


def test_without_a_log_folder_only_the_latest_sessions_stay_in_memory(wall: ManualTime) -> None:
    from yolo_robot.web.archive import MAX_SESSIONS_IN_MEMORY

    c = PanelController("sunny", seed=5, wall=wall)
    try:
        for _ in range(MAX_SESSIONS_IN_MEMORY + 3):
            c.start()
        listed = c.sessions()
        assert len(listed) == MAX_SESSIONS_IN_MEMORY
        assert listed[-1]["ended"] is None  # the running one is always there
    finally:
        c.shutdown()
