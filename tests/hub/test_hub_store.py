"""The collector's bookkeeping without a broker: idempotent logs, presence by state age."""

from __future__ import annotations

import json
import stat
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("paho.mqtt.client", reason="pip install 'yolo-robot[hub]'")

from yolo_robot.hub.broker import HubLogin
from yolo_robot.hub.collector import Collector, LogStore


def rec(seq: int) -> dict[str, object]:
    return {"seq": seq, "t": seq / 10, "wall": "x", "type": "phase", "phase": "ü"}


def test_log_store_writes_in_order_once_whatever_the_arrival_order(tmp_path: Path) -> None:
    store = LogStore(tmp_path)
    for seq in (0, 1, 3, 1, 4, 2, 0, 5, 3):
        store.add("r1", "s1", rec(seq))
    path = tmp_path / "r1" / "s1.jsonl"
    lines = path.read_text(encoding="utf-8").splitlines()
    assert [json.loads(x)["seq"] for x in lines] == [0, 1, 2, 3, 4, 5]
    assert lines[0] == '{"seq":0,"t":0.0,"wall":"x","type":"phase","phase":"ü"}'
    assert store.acked("r1", "s1") == 5
    assert store.counts["r1"].duplicates == 3
    assert stat.S_IMODE(path.stat().st_mode) == 0o600  # a child's log: never world-readable
    store.close()


def test_log_store_picks_up_after_a_crash_and_cuts_a_torn_line(tmp_path: Path) -> None:
    path = tmp_path / "r1" / "s1.jsonl"
    path.parent.mkdir(parents=True)
    path.write_text('{"seq":0}\n{"seq":1}\n{"seq":2,"t":', encoding="utf-8")
    store = LogStore(tmp_path)
    assert store.acked("r1", "s1") == 1
    assert not store.add("r1", "s1", rec(1))
    store.add("r1", "s1", rec(2))
    store.close()
    assert [json.loads(x)["seq"] for x in path.read_text().splitlines()] == [0, 1, 2]


def test_lines_collected_before_a_restart_still_count(tmp_path: Path) -> None:
    store = LogStore(tmp_path)
    for seq in range(4):
        store.add("r1", "s1", rec(seq))
        store.add("r1", "s2", rec(seq))
    store.add("r2", "s1", rec(0))
    store.add("r2", "s1", rec(0))
    store.close()
    (tmp_path / "r2" / "s2.jsonl").write_text('{"seq":0}\n{"seq":1,', encoding="utf-8")
    (tmp_path / "notes.txt").write_text("not a robot", encoding="utf-8")
    again = LogStore(tmp_path)
    assert {k: (c.lines, c.duplicates) for k, c in again.counts.items()} == {
        "r1": (8, 0),
        "r2": (2, 0),  # 1 + the complete line of the torn file; duplicates: since this start
    }
    again.add("r1", "s3", rec(0))
    assert again.counts["r1"].lines == 9
    again.close()


@dataclass
class Msg:
    topic: str
    payload: bytes
    retain: bool = False


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_presence_follows_the_age_of_the_state_not_only_the_will(tmp_path: Path) -> None:
    clock = Clock()
    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"), monotonic=clock)

    def status() -> str:
        return str(c.robots_list()[0]["status"])

    c._on_message(None, None, Msg("yolo/v1/r1/connection", b'{"status":"online"}'))
    assert status() == "lost"  # online, but no state yet
    c._on_message(None, None, Msg("yolo/v1/r1/state", b'{"phase":"phase1"}'))
    assert status() == "online"
    clock.now += 1.99
    assert status() == "online"
    clock.now += 0.02  # frozen robot (SIGSTOP, power cut): no state for 2 s
    assert status() == "lost"
    assert c.robots_list()[0]["last_seen_s"] == pytest.approx(2.01)
    c._on_message(None, None, Msg("yolo/v1/r1/state", b'{"phase":"phase1"}'))
    assert status() == "online"
    c._on_message(None, None, Msg("yolo/v1/r1/connection", b'{"status":"lost"}'))  # its will
    assert status() == "lost"
    c._on_message(None, None, Msg("yolo/v1/r1/connection", b'{"status":"offline"}'))
    assert status() == "offline"
    # A retained state (the hub just started) proves nothing: lost until a fresh one comes.
    c._on_message(None, None, Msg("yolo/v1/r1/connection", b'{"status":"online"}'))
    c._on_message(None, None, Msg("yolo/v1/r1/state", b"{}", retain=True))
    assert status() == "lost"
    # Names that are not robots, and junk, are ignored.
    c._on_message(None, None, Msg("yolo/v1/all/cmd", b'{"cmd":"stop"}'))
    c._on_message(None, None, Msg("yolo/v1/R#/state", b"{}"))
    c._on_message(None, None, Msg("yolo/v1/r2/state", b"not json"))
    assert [r["name"] for r in c.robots_list()] == ["r1"]
    # A robot's live-view link is shown only if it is a web address.
    c._on_message(None, None, Msg("yolo/v1/r1/info", b'{"panel_url": "javascript:alert(1)"}'))
    assert c.robots_list()[0]["panel_url"] is None
    c._on_message(None, None, Msg("yolo/v1/r1/info", b'{"panel_url": "http://r1.local:8765/"}'))
    assert c.robots_list()[0]["panel_url"] == "http://r1.local:8765/"


def test_an_ended_or_gone_session_is_neither_held_nor_running(tmp_path: Path) -> None:
    clock = Clock()
    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"), monotonic=clock)

    def view() -> dict[str, object]:
        return c.robots_list()[0]

    c._on_message(None, None, Msg("yolo/v1/r1/connection", b'{"status":"online"}'))
    c._on_message(None, None, Msg("yolo/v1/r1/state", b'{"status":"running","touched":true}'))
    assert (view()["touched"], view()["session_status"]) == (True, "running")
    # An older robot that still says touched after its session ended: not held.
    c._on_message(None, None, Msg("yolo/v1/r1/state", b'{"status":"ended","touched":true}'))
    assert (view()["touched"], view()["session_status"]) == (False, "ended")
    # Its last word was running, then it went: lost, and nobody knows if it still runs.
    c._on_message(None, None, Msg("yolo/v1/r1/state", b'{"status":"running","touched":true}'))
    clock.now += 2.5
    assert (view()["status"], view()["session_status"], view()["touched"]) == (
        "lost",
        "unknown",
        False,
    )
    c._on_message(None, None, Msg("yolo/v1/r1/connection", b'{"status":"offline"}'))
    assert (view()["status"], view()["session_status"]) == ("offline", "unknown")


def _fake_agent(
    calls: list[str], *, fail_publish: bool = False, clock: Callable[[], float] | None = None
) -> Any:
    from yolo_robot.hub.robot import RobotAgent
    from yolo_robot.web.snapshot import PanelState, PanelStatus, Snapshot

    class Client:
        def __init__(self) -> None:
            self.qos: dict[str, int] = {}

        def publish(self, topic: str, payload: bytes, qos: int, retain: bool) -> None:
            if fail_publish:
                raise OSError("the network is gone")
            calls.append(f"publish {topic} {json.loads(payload)}")
            self.qos[topic] = qos

    class Controller:
        def __init__(self) -> None:
            self.event_listeners: list[object] = []
            self.wakers: list[object] = []

        def stop(self, reason: str) -> None:
            calls.append(f"stop {reason}")

        def state(self) -> PanelState:
            return PanelState(1, PanelStatus("ended", "hub_stop"), Snapshot())

    agent = RobotAgent(
        Controller(),  # type: ignore[arg-type]
        HubLogin("mqtt://127.0.0.1:1", "r1", "x"),
        monotonic=clock or Clock(),
    )
    agent._client = Client()  # type: ignore[assignment]
    return agent


def test_a_robot_queues_its_stop_answer_before_it_stops_the_session() -> None:
    """The answer to STOP is queued before the session thread is woken (which would
    otherwise take the interpreter to end the session while the answer waits); at QoS 0,
    so no PUBACK wakes the robot again."""
    calls: list[str] = []
    agent = _fake_agent(calls)
    agent._on_message(None, None, Msg("yolo/v1/all/cmd", b'{"cmd":"stop","cmd_id":"c1"}'))
    assert calls == [
        "publish yolo/v1/r1/cmd/result {'cmd_id': 'c1', 'ok': True}",
        "stop hub_stop",
    ]
    assert agent._client.qos["yolo/v1/r1/cmd/result"] == 0


def test_a_robot_stops_even_when_its_answer_cannot_be_sent() -> None:
    calls: list[str] = []
    agent = _fake_agent(calls, fail_publish=True)
    with pytest.raises(OSError):
        agent._on_message(None, None, Msg("yolo/v1/all/cmd", b'{"cmd":"stop","cmd_id":"c1"}'))
    assert calls == ["stop hub_stop"]


def test_a_robot_holds_its_last_lines_and_state_for_a_moment_after_a_stop() -> None:
    """A STOP ALL ends every session at once: each robot's answer goes out first, and the
    session's last lines and state STOP_QUIET later, not among the other robots' answers."""
    from yolo_robot.hub.robot import STOP_QUIET

    calls: list[str] = []
    clock = Clock()
    agent = _fake_agent(calls, clock=clock)
    agent._connected = True
    agent._on_message(None, None, Msg("yolo/v1/panels/hub/connection", b'{"status":"online"}'))
    agent._on_record({"seq": 0, "type": "session_start", "session_id": "s1", "t": 0})
    assert agent._step() == 0.0  # playing: sent at once
    assert [c.split(" ")[1] for c in calls] == ["yolo/v1/r1/log", "yolo/v1/r1/state"]
    calls.clear()
    agent._on_message(None, None, Msg("yolo/v1/all/cmd", b'{"cmd":"stop","cmd_id":"c1"}'))
    agent._on_record({"seq": 1, "type": "session_end", "t": 3})
    # The session's end does not wake the sender: it would only wait, in the moment the
    # other robots' answers need the processor.
    assert not agent._wake.is_set()
    assert agent._step() == pytest.approx(STOP_QUIET)
    assert calls == [
        "publish yolo/v1/r1/cmd/result {'cmd_id': 'c1', 'ok': True}",
        "stop hub_stop",
    ]
    clock.now += STOP_QUIET / 2
    assert agent._step() == pytest.approx(STOP_QUIET / 2)
    assert len(calls) == 2
    clock.now += STOP_QUIET / 2
    assert agent._step() == 0.0
    assert [c.split(" ")[1] for c in calls[2:]] == ["yolo/v1/r1/log", "yolo/v1/r1/state"]
    assert "'session_end'" in calls[2]
    # Once the hold is over, a new line wakes the sender again.
    agent._on_record({"seq": 2, "type": "note", "t": 3})
    assert agent._wake.is_set()
    # Other commands answer without holding anything back.
    agent._on_message(None, None, Msg("yolo/v1/r1/cmd", b'{"cmd":"ping","cmd_id":"c2"}'))
    assert agent._step() == 0.0
    # STOP pressed again and again: the state (the robot's heartbeat) still goes out.
    calls.clear()
    clock.now += 0.3  # the state period is over
    agent._on_message(None, None, Msg("yolo/v1/all/cmd", b'{"cmd":"stop","cmd_id":"c3"}'))
    assert agent._step() == 0.0
    assert "stop hub_stop" in calls
    published = [c.split(" ")[1] for c in calls if c.startswith("publish")]
    assert published == ["yolo/v1/r1/cmd/result", "yolo/v1/r1/state"]
    clock.now += 1.01
    agent._on_message(None, None, Msg("yolo/v1/all/cmd", b'{"cmd":"stop","cmd_id":"c4"}'))
    assert agent._step() == pytest.approx(STOP_QUIET)


def test_the_sender_sends_the_state_when_the_hold_after_a_stop_is_over() -> None:
    """Even with nothing else due (a STOP to a robot already stopped, its next periodic
    state far off) and nothing waking it, the sender's own thread sends the state at its
    first round after the hold."""
    import threading

    calls: list[str] = []
    agent = _fake_agent(calls, clock=time.monotonic)  # the sender's thread waits for real
    sent = threading.Event()

    class Client:
        def publish(self, topic: str, payload: bytes, qos: int, retain: bool) -> None:
            calls.append(topic)
            if topic.endswith("/state"):
                sent.set()

    agent._client = Client()
    agent._connected = True
    agent.state_period = 30.0  # no periodic state during the test
    agent._next_state = agent.monotonic() + 30.0
    agent._on_message(None, None, Msg("yolo/v1/all/cmd", b'{"cmd":"stop","cmd_id":"c1"}'))
    thread = threading.Thread(target=agent._run, daemon=True)
    thread.start()
    try:
        assert sent.wait(10.0), "the state never went out after the hold"
    finally:
        agent._closing.set()
        thread.join(5.0)
    assert calls == ["yolo/v1/r1/cmd/result", "stop hub_stop", "yolo/v1/r1/state"]


def test_a_robot_batches_its_log_lines_only_for_hubs_that_take_batches() -> None:
    """A hub of 0.5.0 reads one ``record`` per message; a newer one says ``log_batches``."""
    calls: list[str] = []
    agent = _fake_agent(calls)
    agent._on_record({"seq": 0, "type": "session_start", "session_id": "s1", "t": 0})
    agent._on_record({"seq": 1, "type": "touch", "t": 1})
    agent._connected = True
    old = b'{"status":"online"}'
    agent._on_message(None, None, Msg("yolo/v1/panels/hub/connection", old))
    agent._send()
    assert [c.split(" ", 2)[2] for c in calls] == [
        "{'session_id': 's1', 'record': {'seq': 0, 'type': 'session_start', "
        "'session_id': 's1', 't': 0}}",
        "{'session_id': 's1', 'record': {'seq': 1, 'type': 'touch', 't': 1}}",
    ]
    calls.clear()
    new = b'{"status":"online","log_batches":true}'
    agent._on_message(None, None, Msg("yolo/v1/panels/hub/connection", new))
    agent._on_record({"seq": 2, "type": "touch", "t": 2})
    agent._on_record({"seq": 3, "type": "touch", "t": 3})
    agent._send()
    assert [c.split(" ", 2)[2] for c in calls] == [
        "{'session_id': 's1', 'records': [{'seq': 2, 'type': 'touch', 't': 2}, "
        "{'seq': 3, 'type': 'touch', 't': 3}]}"
    ]


def test_the_collector_takes_batched_records_and_the_single_record_of_older_robots(
    tmp_path: Path,
) -> None:
    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    batch = {"session_id": "s1", "records": [rec(0), rec(1), rec(2)]}
    c._on_message(None, None, Msg("yolo/v1/r1/log", json.dumps(batch).encode()))
    old = {"session_id": "s1", "record": rec(3)}  # yolo-robot 0.5.0: one record a message
    c._on_message(None, None, Msg("yolo/v1/r1/log", json.dumps(old).encode()))
    c._on_message(None, None, Msg("yolo/v1/r1/log", b'{"session_id":"s1","records":[1,"x"]}'))
    assert c._acks == {}  # acknowledged only once synced, at the next tick
    c._sync_logs()
    c.store.close()
    lines = (tmp_path / "logs" / "r1" / "s1.jsonl").read_text(encoding="utf-8").splitlines()
    assert [json.loads(line)["seq"] for line in lines] == [0, 1, 2, 3]
    assert c._acks == {"r1": {"s1": 3}}


def test_commands_are_refused_while_the_hub_has_no_broker(tmp_path: Path) -> None:
    """Nothing is queued to fire later: the person is told, and the API says 503."""
    pytest.importorskip("starlette", reason="pip install 'yolo-robot[web]'")
    from starlette.testclient import TestClient

    from yolo_robot.hub.app import create_hub_app
    from yolo_robot.hub.topics import HubNotConnected

    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))  # never connected
    with pytest.raises(HubNotConnected, match="not connected to the broker at mqtt://127"):
        c.stop_all()
    assert c.commands == {}
    with TestClient(create_hub_app(c), base_url="http://127.0.0.1:8766") as client:
        for path in ("/api/stop-all", "/api/robots/r1/start", "/api/groups/g1/stop"):
            r = client.post(path)
            assert r.status_code == 503, path
            assert "not connected to the broker" in r.json()["error"]


def test_only_a_stop_is_sent_again_after_the_hub_loses_its_link(tmp_path: Path) -> None:
    """paho sends an unacknowledged QoS 1 message again on reconnecting (with a fresh
    expiry): right for a STOP, wrong for a START that would fire whenever the link came
    back. So a STOP goes at QoS 1 and every other command at QoS 0."""
    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    sent: list[tuple[str, int]] = []

    class Client:
        def publish(self, topic: str, payload: bytes, qos: int, retain: bool, props: Any) -> None:
            sent.append((json.loads(payload)["cmd"], qos))

    c._cmd_client = Client()  # type: ignore[assignment]
    c._cmd_connected.set()
    c.stop_all()
    c.send("start", robot="r1")
    c.send("stop", group="g1")
    c.send("character", robot="r1", character="mickey")
    assert sent == [("stop", 1), ("start", 0), ("stop", 1), ("character", 0)]


def _connected_collector(tmp_path: Path) -> tuple[Collector, list[str]]:
    """A collector whose command connection is up and records the topics it publishes."""
    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    sent: list[str] = []

    class Client:
        def publish(self, topic: str, payload: bytes, qos: int, retain: bool, props: Any) -> None:
            sent.append(topic)

    c._cmd_client = Client()  # type: ignore[assignment]
    c._cmd_connected.set()
    return c, sent


def test_the_api_refuses_bad_requests_before_anything_is_sent(tmp_path: Path) -> None:
    pytest.importorskip("starlette", reason="pip install 'yolo-robot[web]'")
    from starlette.testclient import TestClient

    from yolo_robot.hub.app import MAX_BODY_BYTES, create_hub_app

    c, sent = _connected_collector(tmp_path)
    deep = '{"character":' + "[" * 1500 + "]" * 1500 + "}"  # within the size limit
    with TestClient(create_hub_app(c), base_url="http://127.0.0.1:8766") as client:
        cases = [
            ("/api/robots/r1/start?wait=abc", None, 400, "wait must be 0 to 10 seconds"),
            ("/api/robots/r1/start?wait=nan", None, 400, "wait must be 0 to 10 seconds"),
            ("/api/robots/r1/start?wait=-5", None, 400, "wait must be 0 to 10 seconds"),
            ("/api/robots/r1/start", "x" * (MAX_BODY_BYTES + 1), 413, "nothing was sent"),
            ("/api/robots/r1/stop", "x" * 100_000, 413, "at most 4096 bytes"),
            ("/api/stop-all", "x" * 100_000, 413, "at most 4096 bytes"),
            ("/api/groups/g1/stop", "x" * 100_000, 413, "at most 4096 bytes"),
            ("/api/robots/r01%0A/stop", None, 400, "robot name 'r01\\n'"),
            ("/api/groups/kids%0A/stop", None, 400, "group name 'kids\\n'"),
            ("/api/robots/r1/character", deep, 400, "nested more than"),
            ("/api/robots/r1/character", "x" * (MAX_BODY_BYTES + 1), 413, "at most 4096 bytes"),
            ("/api/robots/r1/character", '{"character": 7}', 400, '{"character": NAME}'),
            ("/api/robots/r1/fly", None, 404, "unknown action 'fly'"),
        ]
        for path, body, status, words in cases:
            r = client.post(path, content=body)
            assert (r.status_code, words in r.json()["error"]) == (status, True), (path, r.text)
        assert sent == []
        assert client.post("/api/robots/r1/start?wait=0").status_code == 200
    assert sent == ["yolo/v1/r1/cmd"]


def test_waiting_requests_never_hold_up_a_stop_alls_answer(tmp_path: Path) -> None:
    """Six ``?wait=10`` requests for a robot that never answers filled the server's
    thread pool (6 threads on 2 cores): a STOP ALL's answer then came 10 s late."""
    import asyncio

    httpx = pytest.importorskip("httpx", reason="pip install 'yolo-robot[dev]'")

    from yolo_robot.hub.app import create_hub_app

    c, sent = _connected_collector(tmp_path)

    async def scene() -> dict[str, Any]:
        transport = httpx.ASGITransport(app=create_hub_app(c))
        async with httpx.AsyncClient(transport=transport, base_url="http://127.0.0.1") as client:
            waiting = [
                asyncio.create_task(client.post("/api/robots/ghost/start?wait=10"))
                for _ in range(12)
            ]
            while len(sent) < 12:  # all twelve sent, each waiting for its answer
                await asyncio.sleep(0.01)
            # No robot is known, so STOP ALL has no target: answered at once.
            stop = await asyncio.wait_for(client.post("/api/stop-all?wait=2"), 5)
            assert not any(t.done() for t in waiting)
            for t in waiting:
                t.cancel()
            await asyncio.gather(*waiting, return_exceptions=True)
            return dict(stop.json())

    answer = asyncio.run(asyncio.wait_for(scene(), 20))
    assert answer["targets"] == [] and answer["missing"] == []


def _log_message(c: Collector, robot: str, records: list[dict[str, Any]]) -> None:
    """One message from the robot, then the collector's next tick (sync, then acks)."""
    body = json.dumps({"session_id": "s1", "records": records}).encode()  # ASCII escapes
    c._on_message(None, None, Msg(f"yolo/v1/{robot}/log", body))
    c._sync_logs()


def test_a_line_with_a_lone_surrogate_is_stored_escaped_and_reads_back_as_it_came(
    tmp_path: Path,
) -> None:
    from yolo_robot.errors import LogError
    from yolo_robot.log import read_log

    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    odd = {**rec(1), "phase": "\ud800 and ü"}
    header = {"seq": 0, "t": 0, "wall": "x", "type": "session_start", "schema_version": 2}
    _log_message(c, "r1", [header, odd, rec(2)])
    assert c._acks == {"r1": {"s1": 2}}
    c.store.close()
    path = tmp_path / "logs" / "r1" / "s1.jsonl"
    lines = path.read_bytes().splitlines()
    assert lines[1] == b'{"seq":1,"t":0.1,"wall":"x","type":"phase","phase":"\\ud800 and \\u00fc"}'
    assert [json.loads(line) for line in lines] == [header, odd, rec(2)]
    # the project's reader still refuses text that is not Unicode, saying where
    with pytest.raises(LogError, match="line 2: holds a string that is not valid Unicode"):
        read_log(path)


class _FailingFile:
    """An open log file on a disk that has just filled up."""

    def __init__(self, real: Any) -> None:
        self.real = real

    def write(self, text: str) -> int:
        self.real.write(text[: len(text) // 2])  # half a line reached the disk
        self.real.flush()
        raise OSError(28, "No space left on device")

    def flush(self) -> None:
        pass

    def fileno(self) -> int:
        return int(self.real.fileno())

    def close(self) -> None:
        self.real.close()


def test_nothing_past_a_failed_write_is_acknowledged_and_the_hub_says_why(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    _log_message(c, "r1", [rec(0), rec(1), rec(2)])
    assert c._acks["r1"]["s1"] == 2
    sf = c.store._files[("r1", "s1")]
    sf.file = _FailingFile(sf.file)  # type: ignore[assignment]
    _log_message(c, "r1", [rec(3), rec(4), rec(5)])
    assert c._acks["r1"]["s1"] == 2  # the robot keeps 3..5 and sends them again
    path = tmp_path / "logs" / "r1" / "s1.jsonl"
    error = f"cannot write {path}: No space left on device"
    assert [r.getMessage() for r in caplog.records] == [
        f"hub: {error}; lines from seq 3 on are not acknowledged (the robot keeps them and "
        "sends them again)"
    ]
    assert c.robots_list()[0]["log"] == {"lines": 3, "duplicates": 0, "error": error}
    # the disk has room again: the re-sent lines follow the last whole one, the torn one cut
    _log_message(c, "r1", [rec(3), rec(4), rec(5)])
    assert c._acks["r1"]["s1"] == 5
    # (4 and 5 of the failed message waited, unacknowledged, for 3: their copies are dropped)
    assert c.robots_list()[0]["log"] == {"lines": 6, "duplicates": 2, "error": None}
    c.store.close()
    assert [json.loads(x)["seq"] for x in path.read_text().splitlines()] == list(range(6))


def test_a_line_is_acknowledged_only_once_it_is_synced_to_disk(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import os

    synced: list[int] = []
    real_fsync = os.fsync

    def fsync(fd: int) -> None:
        synced.append(fd)
        if len(synced) == 2:
            raise OSError(5, "Input/output error")
        real_fsync(fd)

    monkeypatch.setattr("yolo_robot.hub.collector.os.fsync", fsync)
    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    for records in ([rec(0), rec(1)], [rec(2), rec(3)]):  # two messages within one tick
        body = json.dumps({"session_id": "s1", "records": records}).encode()
        c._on_message(None, None, Msg("yolo/v1/r1/log", body))
    assert c._acks == {} and synced == []  # written, not yet synced: not acknowledged
    c._sync_logs()
    assert len(synced) == 1 and c._acks["r1"]["s1"] == 3  # one sync for the whole tick
    _log_message(c, "r1", [rec(4), rec(5)])
    assert c._acks["r1"]["s1"] == 3  # written, but the sync failed: not acknowledged
    _log_message(c, "r1", [rec(4), rec(5)])
    assert c._acks["r1"]["s1"] == 5
    c.store.close()


def test_a_result_counts_only_from_the_robot_the_command_went_to(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    from yolo_robot.hub.collector import CommandRecord

    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    c.commands["abc"] = record = CommandRecord("abc", "stop", 0.0, ("r1",))
    answer = b'{"cmd_id":"abc","ok":true}'
    c._on_cmd_message(None, None, Msg("yolo/v1/r2/cmd/result", answer))
    assert record.results == {}
    assert "r2 answered command abc, which was not sent to it: ignored" in caplog.text
    c._on_cmd_message(None, None, Msg("yolo/v1/r1/cmd/result", answer))
    assert list(record.results) == ["r1"]
