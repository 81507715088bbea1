"""``replay LOG --panel``: the feed's state at given times, read-only, served to the page."""

from __future__ import annotations

import random
from pathlib import Path
from typing import Any

import pytest
from starlette.testclient import TestClient

from tests.research.research_helpers import StubRecognizer
from tests.web.web_support import WS_URL
from yolo_robot.apps.cli import main
from yolo_robot.behaviors.sync import SyncFlash
from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.characters import find_character
from yolo_robot.clock import ManualTime, VirtualClock
from yolo_robot.errors import PanelError
from yolo_robot.log import SessionLog, read_log
from yolo_robot.planner import Decision
from yolo_robot.research.replay import ReplayFeed
from yolo_robot.scenario import find_scenario
from yolo_robot.session import Session
from yolo_robot.web import server
from yolo_robot.web.app import create_app
from yolo_robot.web.replay import ReplayController


def _hexes(light: Any) -> str:
    return "#" + "".join(f"{min(255, max(0, round(c * 255))):02x}" for c in light.emitted())


def _close(a: str, b: str, counts: int = 2) -> bool:
    return all(abs(int(a[i : i + 2], 16) - int(b[i : i + 2], 16)) <= counts for i in (1, 3, 5))


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[tuple[float, Any]]]:
    """A session's log, and what its planner showed at each tick (the truth to replay)."""
    sc = find_scenario("taps")
    ch = find_character("exuberant")
    path = tmp_path_factory.mktemp("replay") / "s.jsonl"
    seen: list[tuple[float, Any]] = []

    def tick(session: Session, decision: Decision) -> None:
        p = session.planner
        run = p.current
        seen.append(
            (
                session.now,
                (
                    _hexes(p.light),
                    p.phase.value,
                    p.held,
                    None if run is None else (run.behavior.name, run.role.value),
                ),
            )
        )

    session = Session(
        clock=VirtualClock(),
        character=ch,
        body=SimBody(SimWorld(sc.child_actions(random.Random(5)))),
        recognizer=StubRecognizer(),
        seed=5,
        log=SessionLog(path),
        max_seconds=200.0,
        sync=SyncFlash(),
        metadata={"participant_id": "P07"},
    )
    session.tick_listeners.append(tick)
    session.run()
    return path, seen


def test_feed_state_matches_what_the_session_showed(
    recorded: tuple[Path, list[tuple[float, Any]]],
) -> None:
    path, seen = recorded
    feed = ReplayFeed(read_log(path))
    checked = same_light = 0
    for t, (light, phase, held, run) in seen[::7]:
        s = feed.state_at(t)
        b = s["behavior"]
        assert s["phase"] == phase, t
        assert s["held"] == held, t
        assert (None if b is None else (b["name"], b["role"])) == run, t
        checked += 1
        same_light += _close(s["light"]["emitted"], light)
    assert checked > 1000
    # the light is re-sampled from the logged parts: within 2 of 255 per channel (the log
    # rounds times to the µs), except on the ticks right at a change of behaviour
    assert same_light / checked > 0.98, (same_light, checked)
    creative = [r for r in feed.records if r.get("role") in ("creativity", "social")]
    assert creative, "the scenario earns responses"
    r = creative[0]
    why = feed.state_at(r["t"] + 0.01)["behavior"]["info"]
    assert why["trigger"] == "touch_end"


def test_feed_tolerates_a_cut_log(recorded: tuple[Path, list[tuple[float, Any]]]) -> None:
    path, _ = recorded
    data = path.read_bytes()
    cut = data[: len(data) // 2 + 17]  # mid-line, a behaviour still running
    short = path.with_name("cut.jsonl")
    short.write_bytes(cut)
    feed = ReplayFeed(read_log(short))
    assert feed.end_time > 0
    s = feed.state_at(feed.end_time)
    assert s["ended"] is True and s["light"]["emitted"].startswith("#")
    assert feed.state_at(feed.end_time / 2)["phase"] in ("rising_action", "climax", "none")


def test_replay_controller_is_read_only_and_publishes_in_time(
    recorded: tuple[Path, list[tuple[float, Any]]],
) -> None:
    path, _ = recorded
    c = ReplayController(read_log(path), speed=1.0)
    c.publish_at(0.1)  # during the first flash of the start sync pattern: white
    s = c.snapshot()
    assert s["light"]["emitted"] == "#ffffff" and s["behavior"]["role"] == "sync"
    first = [e["type"] for e in c.events_since(0)[0]]
    assert first[0] == "session_start" and "touch_start" not in first
    c.publish_at(c.feed.end_time)
    events, _ = c.events_since(0, limit=100_000)
    assert len(events) == len(list(read_log(path)))
    for call in (c.hold, c.release, lambda: c.play("hello"), lambda: c.set_speed(2.0)):
        with pytest.raises(PanelError, match="replay"):
            call()
    assert c.config()["behaviours"] == [] and c.config()["replay"]["seconds"] > 0


def test_the_server_streams_the_replay(recorded: tuple[Path, list[tuple[float, Any]]]) -> None:
    path, _ = recorded
    machine = ManualTime()  # the replay's clock: 20 ms of it (4 s of the log) a frame
    c = ReplayController(read_log(path), speed=200.0, monotonic=machine)
    c.start()
    try:
        with TestClient(create_app(c), base_url="http://127.0.0.1") as client:
            assert client.get("/api/config").json()["replay"]["session_id"]
            with client.websocket_connect(WS_URL) as ws:
                seen_types: set[str] = set()
                roles: set[str] = set()
                for _ in range(400):
                    msg = ws.receive_json()
                    if msg["type"] != "state":
                        continue
                    seen_types.update(e["type"] for e in msg["events"])
                    # Roles from the streamed events, not the sampled state: a frame
                    # may come after a whole behaviour.
                    roles.update(e["role"] for e in msg["events"] if e["type"] == "behavior_start")
                    if msg["status"] == "ended":
                        break
                    machine.advance(0.02)
                assert msg["status"] == "ended" and msg["end_reason"] == "replay_end"
                assert {"touch_start", "behavior_start", "phase"} <= seen_types
                assert "hello" in roles
                ws.send_json({"type": "hold"})
                while (reply := ws.receive_json())["type"] == "state":
                    pass
                assert reply["type"] == "error" and "replay" in reply["message"]
            state = client.get("/api/state").json()
            assert state["replay"] is True and state["status"] == "ended"
    finally:
        c.shutdown()


def test_replay_panel_command(
    recorded: tuple[Path, list[tuple[float, Any]]], monkeypatch: pytest.MonkeyPatch
) -> None:
    path, _ = recorded
    served: list[Any] = []

    def fake_serve(controller: Any, **kw: Any) -> int:
        served.append((controller, kw))
        controller.shutdown()
        return 0

    monkeypatch.setattr(server, "serve_panel", fake_serve)
    args = ["replay", str(path), "--panel", "--speed", "4", "--port", "0", "--no-browser"]
    assert main(args) == 0
    ((controller, kw),) = served
    assert isinstance(controller, ReplayController) and controller.replay_speed == 4.0
    assert kw["port"] == 0 and kw["open_browser"] is False and kw["title"] == "YOLO replay"
