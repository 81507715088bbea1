"""The hub and robots over a real Mosquitto: logins, ACL, logs, presence, commands, locks."""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from tests.hub.conftest import HubEnv
from yolo_robot.hub import mqtt as hubmqtt
from yolo_robot.hub.broker import HubLogin
from yolo_robot.hub.robot import RobotAgent


def wait_for(what: Callable[[], bool], timeout: float = 10.0, step: float = 0.02) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if what():
            return True
        time.sleep(step)
    return what()


class Probe:
    """A bare paho client: what does the broker let this login do?"""

    def __init__(self, login: HubLogin, client_id: str) -> None:
        self.messages: list[tuple[str, Any, Any]] = []
        self.connack: Any = None
        self.connected = threading.Event()
        self.client = hubmqtt.new_client(client_id, login)
        self.client.reconnect_delay_set(1, 1)
        self.client.on_connect = self._on_connect
        self.client.on_message = lambda c, u, m: self.messages.append(
            (m.topic, hubmqtt.loads(m.payload), m.properties)
        )
        hubmqtt.connect(self.client, login)

    def _on_connect(self, client: Any, userdata: Any, flags: Any, rc: Any, props: Any) -> None:
        self.connack = rc
        if not rc.is_failure:
            self.connected.set()

    def close(self) -> None:
        self.client.disconnect()
        self.client.loop_stop()


def test_generated_config_has_the_settings_that_keep_every_line(hub: HubEnv) -> None:
    conf = hub.broker.conf.read_text()
    for line in (
        "allow_anonymous false",
        "set_tcp_nodelay true",
        "persistence true",
        "autosave_on_changes false",
        "max_queued_messages 200000",
        f"listener {hub.broker.settings.port} 127.0.0.1",
    ):
        assert line in conf.splitlines()
    # Mosquitto accepted every line: it runs and logged no error about its config.
    assert hub.broker.process is not None and hub.broker.process.poll() is None
    log = (hub.data / "broker" / "mosquitto.log").read_text()
    assert "Error" not in log and "running" in log


def test_wrong_password_is_refused_and_a_robot_cannot_pose_as_another(hub: HubEnv) -> None:
    r1 = hub.add_robot("r1")
    hub.add_robot("r2")  # added while the broker runs: it re-reads its files (SIGHUP)
    bad = Probe(HubLogin(hub.url, "r1", "not-the-password"), "bad")
    try:
        assert wait_for(lambda: bad.connack is not None, 5)
        assert bad.connack.is_failure and not bad.connected.is_set()
    finally:
        bad.close()
    watcher = Probe(hub.login, "watcher")
    robot = Probe(r1, "r1-probe")
    try:
        assert watcher.connected.wait(5) and robot.connected.wait(5)
        watcher.client.subscribe("yolo/v1/#", qos=1)
        time.sleep(0.3)
        robot.client.publish("yolo/v1/r2/state", b'{"status":"forged"}', qos=1)
        robot.client.publish("yolo/v1/r1/cmd", b'{"cmd":"forged"}', qos=1)
        robot.client.publish("yolo/v1/all/cmd", b'{"cmd":"stop","cmd_id":"x"}', qos=1)
        robot.client.publish("yolo/v1/r1/state", b'{"status":"mine"}', qos=1)
        assert wait_for(lambda: any(t == "yolo/v1/r1/state" for t, _, _ in watcher.messages))
        time.sleep(0.3)
        assert [t for t, _, _ in watcher.messages] == ["yolo/v1/r1/state"]
    finally:
        watcher.close()
        robot.close()


def test_logs_are_collected_exactly_as_the_robots_journal_them(hub: HubEnv) -> None:
    collector = hub.collector()
    robots = [hub.robot(f"r{i}", seed=i) for i in (1, 2)]
    assert wait_for(lambda: [r["status"] for r in collector.robots_list()] == ["online"] * 2)
    assert wait_for(lambda: all(len(r.controller.log_records()) > 20 for r in robots), 20)
    for r in robots:
        r.controller.stop()
        assert r.controller.wait_ended()
    collected_files = []
    for r in robots:
        sid = r._current.session_id if r._current else ""
        local = next((hub.data / "robots" / r.name).glob("*.jsonl"))
        collected = hub.data / "logs" / r.name / f"{sid}.jsonl"
        collected_files.append(collected)
        want = local.read_bytes()
        assert wait_for(lambda c=collected, w=want: c.exists() and c.read_bytes() == w)
        assert wait_for(lambda j=r._current: j is not None and j.complete)
    # What the API counts is what was written (a line received twice is dropped, counted
    # apart under "duplicates").
    counts = {r["name"]: r["log"]["lines"] for r in collector.robots_list()}
    assert counts == {r.name: len(r.controller.log_records()) for r in robots}
    # The research tools read collected logs as any other.
    from yolo_robot.apps.cli import main

    out = hub.data / "export"
    assert main(["export", "--to", "csv", "--out", str(out), *map(str, collected_files)]) == 0
    assert len(list(out.glob("*.csv"))) == 2


def test_no_line_lost_across_a_hub_crash_and_a_broker_restart(hub: HubEnv) -> None:
    collector = hub.collector()
    robot = hub.robot("r1", speed=10.0)
    assert wait_for(lambda: len(robot.controller.log_records()) > 5)
    # The hub dies without a word (its session and last will stay with the broker).
    for client in (collector._client, collector._cmd_client):
        client._sock_close()
        client.loop_stop()
    collector.store.close()
    n = len(robot.controller.log_records())
    assert wait_for(lambda: len(robot.controller.log_records()) > n + 10, 20)
    hub.broker.stop()  # the broker restarts while the hub is away (its store is saved)
    n = len(robot.controller.log_records())
    assert wait_for(lambda: len(robot.controller.log_records()) > n + 5, 20)  # plays on
    hub.broker.start()
    again = hub.collector()
    assert wait_for(lambda: len(robot.controller.log_records()) > n + 15, 20)
    robot.controller.stop()
    assert robot.controller.wait_ended()
    journal = robot._current
    assert journal is not None
    local = next((hub.data / "robots" / "r1").glob("*.jsonl")).read_bytes()
    collected = hub.data / "logs" / "r1" / f"{journal.session_id}.jsonl"
    assert wait_for(lambda: collected.exists() and collected.read_bytes() == local, 20)
    assert wait_for(lambda: journal.complete)
    assert again.robots_list()[0]["status"] == "online"


def test_stop_all_reaches_every_robot_and_locks_hold_other_commands(hub: HubEnv) -> None:
    a = hub.collector("hub")
    b = hub.collector("panel-b")
    robots = [hub.robot(f"r{i}", seed=i) for i in (1, 2, 3)]
    assert wait_for(
        lambda: all(r["status"] == "online" for r in a.robots_list()) and len(a.robots_list()) == 3
    )
    lock = a.send("lock", robot="r1")
    assert a.wait_results(lock) and lock.results["r1"]["ok"]
    refused = b.send("start", robot="r1")
    assert b.wait_results(refused)
    assert refused.results["r1"] == {
        "ok": False,
        "error": "locked by panel hub",
        "latency_s": refused.results["r1"]["latency_s"],
    }
    stop = b.stop_all()  # any panel may stop every robot, locked or not
    assert b.wait_results(stop)
    assert sorted(stop.results) == ["r1", "r2", "r3"] and all(
        r["ok"] for r in stop.results.values()
    )
    assert wait_for(lambda: all(not r.controller.running for r in robots))
    # The lock holder leaves: the robot is free for the other panel.
    a.close()
    assert wait_for(lambda: robots[0].lock_holder is None)
    start = b.send("start", robot="r1")
    assert b.wait_results(start) and start.results["r1"]["ok"]
    assert wait_for(lambda: robots[0].controller.running)
    change = b.send("character", robot="r2", character="aloof")
    assert b.wait_results(change) and change.results["r2"]["ok"]
    assert wait_for(lambda: robots[1].controller.character.name.lower() == "aloof")


def test_stop_answers_do_not_wait_behind_the_log_connection(
    hub: HubEnv, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Commands and their answers have a connection of their own: with the log
    connection's thread held in a write (a slow SD card), a STOP ALL still gets its
    answer, and the robot stops."""
    collector = hub.collector()
    robot = hub.robot("r1")
    assert wait_for(lambda: [r["status"] for r in collector.robots_list()] == ["online"])
    held, release = threading.Event(), threading.Event()
    write = collector.store.add

    def slow_write(*args: Any) -> bool:
        held.set()
        release.wait(20)
        return write(*args)

    monkeypatch.setattr(collector.store, "add", slow_write)
    try:
        assert held.wait(10), "the robot sent no log line"
        stop = collector.stop_all()
        assert collector.wait_results(stop, 5), "the answer waited behind the log lines"
        assert stop.results["r1"]["ok"]
        assert robot.controller.wait_ended(5)
    finally:
        release.set()


def test_commands_carry_an_mqtt5_message_expiry(hub: HubEnv) -> None:
    collector = hub.collector()
    watcher = Probe(hub.login, "w")
    try:
        assert watcher.connected.wait(5)
        watcher.client.subscribe("yolo/v1/+/cmd", qos=1)
        time.sleep(0.3)
        collector.send("start", robot="r9", expiry=3)
        assert wait_for(lambda: bool(watcher.messages))
        topic, body, props = watcher.messages[0]
        assert topic == "yolo/v1/r9/cmd" and body["cmd"] == "start"
        assert 0 < props.MessageExpiryInterval <= 3
    finally:
        watcher.close()


def test_a_robot_plays_on_without_any_broker(tmp_path: Path) -> None:
    from tests.hub.conftest import free_port
    from yolo_robot.web.controller import PanelController

    controller = PanelController("exuberant", adjustable_time=True, seed=3)
    agent = RobotAgent(controller, HubLogin(f"mqtt://127.0.0.1:{free_port()}", "r1", "x"))
    agent.start()
    controller.start()
    try:
        t0 = controller.snapshot()["ticks"]
        assert wait_for(lambda: controller.snapshot()["ticks"] > t0 + 50, 10)
        assert controller.running and not agent.connected
        assert agent._current is not None and len(agent._current.records) >= 1
    finally:
        agent.close()
        controller.shutdown()
    assert not controller.running


def test_a_restarted_robot_offers_what_the_hub_lacks_of_its_earlier_sessions(
    hub: HubEnv,
) -> None:
    from yolo_robot.web.controller import PanelController

    collector = hub.collector()
    login = hub.add_robot("r1")
    folder = hub.data / "robots" / "r1"
    folder.mkdir(parents=True)
    lines = [
        '{"seq":0,"t":0.0,"wall":"w","type":"session_start","session_id":"a1b2c3d4e5f6"}',
        *(f'{{"seq":{i},"t":{i}.5,"wall":"w","type":"touch_start"}}' for i in range(1, 6)),
    ]
    # The hub had the first three lines when the robot lost power.
    for line in lines[:3]:
        collector.store.add("r1", "a1b2c3d4e5f6", json.loads(line))
    (folder / "old.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    controller = PanelController("exuberant", adjustable_time=True, seed=3)
    agent = RobotAgent(controller, login, journal_dir=folder)
    hub.cleanups += [controller.shutdown, agent.close]
    agent.start()
    collected = hub.data / "logs" / "r1" / "a1b2c3d4e5f6.jsonl"
    assert wait_for(lambda: collected.read_text() == "\n".join(lines) + "\n")
    assert wait_for(lambda: agent.journals["a1b2c3d4e5f6"].complete)


def test_a_group_stop_reaches_the_group_only(hub: HubEnv) -> None:
    collector = hub.collector()
    robots = [
        hub.robot("r1", groups=("blue",)),
        hub.robot("r2", groups=("blue", "red")),
        hub.robot("r3", groups=("red",)),
    ]
    assert wait_for(
        lambda: (
            [r["groups"] for r in collector.robots_list()] == [["blue"], ["blue", "red"], ["red"]]
        )
    )
    stop = collector.send("stop", group="blue")
    assert stop.targets == ("r1", "r2")
    assert collector.wait_results(stop) and sorted(stop.results) == ["r1", "r2"]
    assert wait_for(lambda: not robots[0].controller.running and not robots[1].controller.running)
    assert robots[2].controller.running and "r3" not in stop.results


def test_every_client_socket_has_tcp_nodelay(hub: HubEnv) -> None:
    import socket

    probe = Probe(hub.login, "nodelay")
    try:
        assert probe.connected.wait(5)
        sock = probe.client.socket()
        assert isinstance(sock, socket.socket)
        assert sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY) != 0
    finally:
        probe.close()


def test_the_tls_listener_takes_a_robot_that_trusts_its_certificate(tmp_path: Path) -> None:
    import shutil
    import subprocess

    from tests.hub.conftest import free_port, need_mosquitto
    from yolo_robot.hub.broker import Broker, BrokerSettings, add_robot, load_login

    need_mosquitto()
    if shutil.which("openssl") is None:
        pytest.skip("openssl is not installed (needed to make a test certificate)")
    cert, key = tmp_path / "hub.crt", tmp_path / "hub.key"
    subprocess.run(
        ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1",
         "-subj", "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1",
         "-keyout", str(key), "-out", str(cert)],
        check=True, capture_output=True,
    )  # fmt: skip
    data = tmp_path / "hub"
    tls_port = free_port()
    broker = Broker(
        data,
        BrokerSettings(port=free_port(), tls_port=tls_port, tls_cert=str(cert), tls_key=str(key)),
    )
    path = add_robot(data, "r1", f"mqtts://127.0.0.1:{tls_port}")
    with path.open("a") as f:
        f.write(f'ca = "{cert}"\n')
    broker.start()
    try:
        login = load_login(path)
        assert login.ca == str(cert)
        good = Probe(login, "tls")
        try:
            assert good.connected.wait(10)
        finally:
            good.close()
        untrusting = Probe(HubLogin(login.url, "r1", login.password), "tls-untrusting")
        try:
            assert not untrusting.connected.wait(2)  # the system CAs do not know it
        finally:
            untrusting.close()
    finally:
        broker.stop()


def test_after_stop_all_a_held_robot_is_no_longer_touched(hub: HubEnv) -> None:
    collector = hub.collector()
    robot = hub.robot("r1")
    assert wait_for(lambda: robot.controller.running)
    robot.controller.hold()

    def view() -> dict[str, Any]:
        return collector.robots_list()[0] if collector.robots_list() else {}

    assert wait_for(lambda: view().get("touched") is True and view()["status"] == "online")
    stop = collector.stop_all()
    assert collector.wait_results(stop) and stop.results["r1"]["ok"]
    assert wait_for(lambda: view().get("session_status") == "ended")
    assert view()["touched"] is False
    assert robot._state()["touched"] is False  # the robot says so itself
    assert view()["doing"] is None


def test_a_robot_that_left_is_not_shown_running(hub: HubEnv) -> None:
    collector = hub.collector()
    robot = hub.robot("r1")
    assert wait_for(lambda: collector.robots_list() and collector.robots_list()[0][
        "session_status"] == "running")  # fmt: skip
    robot.close()  # leaves while its session still runs (a SIGTERM'd fleet robot)
    assert wait_for(lambda: collector.robots_list()[0]["status"] == "offline")
    assert collector.robots_list()[0]["session_status"] == "unknown"
    assert collector.robots_list()[0]["touched"] is False


def test_no_payload_a_login_may_publish_ends_the_hubs_reading(
    hub: HubEnv, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.ERROR, "yolo_robot.hub.paho")
    collector = hub.collector()
    calls: list[str] = []
    real_on_log = collector._on_log

    def on_log_once_broken(robot: str, data: dict[str, Any]) -> None:
        calls.append(robot)
        if len(calls) == 1:
            raise RuntimeError("a bug in the hub's own code")
        real_on_log(robot, data)

    monkeypatch.setattr(collector, "_on_log", on_log_once_broken)
    evil = Probe(hub.add_robot("evil"), "evil")
    try:
        assert evil.connected.wait(5)
        deep = b'{"a":' + b"[" * 100_000 + b"]" * 100_000 + b"}"
        evil.client.publish("yolo/v1/evil/info", deep, 1, True)
        evil.client.publish("yolo/v1/evil/log", b'{"session_id":"s1","records":[]}', 1)
        evil.client.publish(
            "yolo/v1/evil/info", b'{"groups":"x","characters":[1,"a"],"color":"red;x"}', 1, True
        )
        evil.client.publish("yolo/v1/evil/connection", b'{"status":"online"}', 1, True)
        assert wait_for(lambda: any(r["name"] == "evil" for r in collector.robots_list()))
        assert wait_for(lambda: calls == ["evil"])
        # the hub's own bug is said (paho's log), not swallowed
        assert wait_for(lambda: "a bug in the hub's own code" in caplog.text)
        robot = hub.robot("r1")
        assert wait_for(lambda: {r["name"]: r["status"] for r in collector.robots_list()}.get("r1")
                        == "online", 15)  # fmt: skip
        assert wait_for(lambda: len(calls) > 1)  # r1's log lines reach the store again
        shown = {r["name"]: r for r in collector.robots_list()}["evil"]
        assert (shown["groups"], shown["characters"], shown["color"]) == ([], ["a"], None)
        assert robot.connected
    finally:
        evil.close()


def test_a_refused_command_says_why_the_hub_has_no_broker(
    hub: HubEnv, caplog: pytest.LogCaptureFixture
) -> None:
    from tests.hub.conftest import free_port
    from yolo_robot.hub.collector import Collector
    from yolo_robot.hub.topics import HubNotConnected

    wrong = Collector(hub.data / "wrong", HubLogin(hub.url, "hub", "not-the-password"))
    nowhere = Collector(
        hub.data / "nowhere", HubLogin(f"mqtt://127.0.0.1:{free_port()}", "hub", "x")
    )
    said = {wrong: "refused the hub: Not authorized", nowhere: "the hub cannot reach the broker"}
    for c, why in ((wrong, "the broker refused the hub's login"), (nowhere, "cannot reach it")):
        caplog.clear()
        with caplog.at_level("WARNING", logger="yolo_robot.hub"):
            c.start()
            try:
                assert wait_for(lambda c=c, why=why: why in c._cmd_down, 10), c._cmd_down
                with pytest.raises(HubNotConnected, match=f"at {c.login.url} \\({why}"):
                    c.stop_all()
                time.sleep(2.5)  # paho retries every second or so: said once all the same
            finally:
                c.close()
        assert caplog.text.count(said[c]) == 1, caplog.text
        assert "command connection" not in caplog.text  # the same login: said once


def test_a_robot_says_once_why_it_cannot_join(
    hub: HubEnv, caplog: pytest.LogCaptureFixture
) -> None:
    from tests.hub.conftest import free_port
    from yolo_robot.hub.robot import RobotAgent
    from yolo_robot.web.controller import PanelController

    hub.add_robot("r1")
    logins = {
        "refused robot r1: Not authorized": HubLogin(hub.url, "r1", "an-old-password"),
        "cannot reach the hub's broker": HubLogin(f"mqtt://127.0.0.1:{free_port()}", "r1", "x"),
    }
    for words, login in logins.items():
        agent = RobotAgent(PanelController("exuberant", adjustable_time=True), login)
        caplog.clear()
        with caplog.at_level("WARNING", logger="yolo_robot.hub"):
            agent.start()
            try:
                assert wait_for(lambda w=words: w in caplog.text, 10), caplog.text
                time.sleep(2.5)  # paho retries every second or so: said once all the same
                assert caplog.text.count(words) == 1, caplog.text
            finally:
                agent.close(flush=0)


def test_a_dropped_link_is_said_once_in_the_hubs_and_the_robots_words(
    hub: HubEnv, caplog: pytest.LogCaptureFixture
) -> None:
    collector = hub.collector()
    robot = hub.robot("r1")
    assert wait_for(lambda: robot.connected and collector._connected.is_set())
    with caplog.at_level("WARNING", logger="yolo_robot.hub"):
        hub.broker.stop()
        assert wait_for(lambda: "the hub lost the broker at" in caplog.text)
        assert wait_for(lambda: "robot r1 lost the hub's broker at" in caplog.text)
        hub.broker.start()
        assert wait_for(lambda: robot.connected and collector._connected.is_set(), 15)
    assert caplog.text.count("robot r1 lost the hub's broker") == 1
    assert "failed to receive on socket" not in caplog.text


def test_pahos_link_errors_are_left_to_the_hubs_own_words(
    caplog: pytest.LogCaptureFixture,
) -> None:
    """Every client said "ERROR: failed to receive on socket" at each broker restart."""
    client = hubmqtt.new_client("x", HubLogin("mqtt://127.0.0.1:1", "r1", "p"))
    assert client.logger is hubmqtt.PAHO_LOG
    err = hubmqtt.paho().MQTT_LOG_ERR
    with caplog.at_level(logging.DEBUG, "yolo_robot.hub.paho"):
        client._easy_log(err, "failed to receive on socket: %s", ConnectionResetError(104, "reset"))
        client._easy_log(err, "Client is not connected. Socket: None).")
        client._easy_log(err, "Caught exception in on_message: %s", RuntimeError("a bug"))
    assert [(r.levelname, r.getMessage()) for r in caplog.records] == [
        ("ERROR", "Caught exception in on_message: a bug")
    ]


def test_a_result_from_a_robot_the_command_did_not_go_to_is_refused(hub: HubEnv) -> None:
    collector = hub.collector()
    r1 = Probe(hub.add_robot("r1"), "r1")
    r2 = Probe(hub.add_robot("r2"), "r2")
    try:
        assert r1.connected.wait(5) and r2.connected.wait(5)
        stop = collector.send("stop", robot="r1")
        answer = json.dumps({"cmd_id": stop.cmd_id, "ok": True}).encode()
        r2.client.publish("yolo/v1/r2/cmd/result", answer).wait_for_publish(5)
        r1.client.publish("yolo/v1/r1/cmd/result", answer).wait_for_publish(5)
        assert collector.wait_results(stop, 5)
        time.sleep(0.2)  # r2's answer, sent first, had time to arrive too
        assert list(stop.results) == ["r1"]
    finally:
        r1.close()
        r2.close()
