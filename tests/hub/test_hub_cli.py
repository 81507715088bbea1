"""The commands: ``hub``, ``hub add-robot``, ``run --hub``, as a teacher would use them."""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import urllib.request
from pathlib import Path
from typing import Any

import pytest

from tests.hub.conftest import free_port, need_mosquitto
from tests.hub.test_hub_mqtt import wait_for
from yolo_robot.apps.cli import main
from yolo_robot.body.config import parse_config
from yolo_robot.hub import broker as hub_broker
from yolo_robot.hub.broker import Broker, HubLogin, load_login, password_hash
from yolo_robot.hub.topics import HubError


def test_add_robot_writes_a_private_login_and_refuses_bad_or_taken_names(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = tmp_path / "hub"
    assert main(["hub", "add-robot", "r1", "--data", str(data), "--url", "mqtt://127.0.0.1:1"]) == 0
    login = load_login(data / "robots" / "r1.toml")
    assert (login.robot, login.url) == ("r1", "mqtt://127.0.0.1:1")
    assert stat.S_IMODE((data / "robots" / "r1.toml").stat().st_mode) == 0o600
    user, hashed = (data / "broker" / "passwd").read_text().strip().split(":", 1)
    salt = __import__("base64").b64decode(hashed.split("$")[3])
    assert user == "r1" and hashed == password_hash(login.password, salt=salt)
    acl = (data / "broker" / "acl").read_text()
    assert "user r1\ntopic write yolo/v1/r1/connection" in acl
    assert "topic write yolo/v1/r2" not in acl
    assert main(["hub", "add-robot", "r1", "--data", str(data)]) == 1
    assert "already has a login" in capsys.readouterr().err
    for bad in ("R1", "all", "a/b", "#", "", "r1\n", "r9\n"):  # "$" matched before a "\n"
        assert main(["hub", "add-robot", bad, "--data", str(data)]) == 1
    assert main(["hub", "add-robot", "r1", "--data", str(data), "--reset"]) == 0
    # --data given before the action counts too
    assert main(["hub", "--data", str(tmp_path / "other"), "add-robot", "r7"]) == 0
    assert load_login(tmp_path / "other" / "robots" / "r7.toml").robot == "r7"
    assert load_login(data / "robots" / "r1.toml").password != login.password


def test_password_hash_is_what_mosquitto_passwd_writes() -> None:
    import base64

    # Written by `mosquitto_passwd -b FILE r01 secret` (Mosquitto 2.0.11).
    known = (
        "$7$101$daa0JqQWGEpeQnwE$AmThef6QuXYQS1jDh3h3etDRS2i3SBsuwSObR7gDigf/4auetAqw4kuQwBJ/"
        "p/Dcs3TaVda1ori3gg9gl1QW8w=="
    )
    assert password_hash("secret", salt=base64.b64decode("daa0JqQWGEpeQnwE")) == known


def test_a_missing_mosquitto_says_how_to_install_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(hub_broker.shutil, "which", lambda *a, **k: None)
    with pytest.raises(HubError, match="apt-get install mosquitto"):
        Broker(tmp_path).start()


def test_robot_config_hub_section(tmp_path: Path) -> None:
    config = parse_config(
        {"hub": {"url": "mqtt://127.0.0.1:1883", "credentials": "hub.toml"}},
        source=str(tmp_path / "robot.toml"),
    )
    assert config.hub.url == "mqtt://127.0.0.1:1883"
    assert config.hub.credentials == str(tmp_path / "hub.toml")
    with pytest.raises(Exception, match=r"hub.url: expected mqtt://"):
        parse_config({"hub": {"url": "http://x"}})
    with pytest.raises(Exception, match=r"hub.colour: unknown key"):
        parse_config({"hub": {"colour": "red"}})


def test_run_needs_the_login_file_to_join(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "--body", "sim", "--hub", "mqtt://127.0.0.1:1"]) == 1
    assert "--hub-credentials" in capsys.readouterr().err


def _get(url: str) -> Any:
    with urllib.request.urlopen(url, timeout=5) as r:
        ctype = r.headers.get("content-type", "")
        return json.loads(r.read()) if ctype.startswith("application/json") else r.read()


def _post(url: str, body: Any = None) -> Any:
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, method="POST")
    req.add_header("Content-Type", "application/json")
    with urllib.request.urlopen(req, timeout=10) as r:
        return json.loads(r.read())


def _spawn(*args: str) -> subprocess.Popen[bytes]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    return subprocess.Popen(
        [sys.executable, "-m", "yolo_robot.apps.cli", *args],
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )


def _reap(procs: list[subprocess.Popen[bytes]], data: Path) -> None:
    """End what a test started, and the Mosquitto a killed hub leaves (the next hub's
    start would end it too)."""
    for p in procs:
        if p.poll() is None:
            p.kill()
            p.wait()
        if p.stderr:
            p.stderr.close()
    Broker(data)._stop_orphan()


def test_hub_and_robots_as_processes(tmp_path: Path) -> None:
    need_mosquitto()
    data = tmp_path / "hub"
    port, mqtt_port = free_port(), free_port()
    base = f"http://127.0.0.1:{port}"
    procs: list[subprocess.Popen[bytes]] = []
    try:
        hub = _spawn(
            "hub",
            "--data",
            str(data),
            "--port",
            str(port),
            "--mqtt-port",
            str(mqtt_port),
            "--no-browser",
        )
        procs.append(hub)
        assert wait_for(lambda: (data / "hub-login.toml").exists() and _up(base), 20), (
            hub.stderr.read().decode() if hub.poll() is not None and hub.stderr else "no hub"
        )
        assert b"STOP ALL" in _get(base + "/")
        robots = {}
        panel_port = free_port()
        for name in ("r1", "r2"):
            assert main(["hub", "add-robot", name, "--data", str(data)]) == 0
            # r1 also serves its own live view, which its tile links to
            panel = ["--panel", "--port", str(panel_port), "--no-browser"] if name == "r1" else []
            robots[name] = _spawn(
                "run",
                "--body",
                "sim",
                "--hub-credentials",
                str(data / "robots" / f"{name}.toml"),
                "--log-dir",
                str(tmp_path / name),
                "--quiet",
                *panel,
            )
            procs.append(robots[name])

        def statuses() -> dict[str, str]:
            return {r["name"]: r["status"] for r in _get(base + "/api/robots")}

        assert wait_for(lambda: statuses() == {"r1": "online", "r2": "online"}, 30)
        live = f"http://localhost:{panel_port}/"
        assert wait_for(lambda: _get(base + "/api/robots")[0]["panel_url"] == live, 10)
        assert b"<html" in _get(live).lower()
        stop = _post(base + "/api/stop-all?wait=5")
        assert sorted(stop["results"]) == ["r1", "r2"] and not stop["missing"]
        assert all(r["ok"] for r in stop["results"].values())
        start = _post(base + "/api/robots/r1/start?wait=5")
        assert start["results"]["r1"]["ok"]
        change = _post(base + "/api/robots/r2/character?wait=5", {"character": "mickey"})
        assert change["results"]["r2"]["ok"]
        assert wait_for(
            lambda: (
                {r["name"]: r["character"] for r in _get(base + "/api/robots")}["r2"] == "Mickey"
            ),
            10,
        )
        # A robot that dies is seen at once (its last will), without waiting for keepalive.
        robots["r2"].kill()
        robots["r2"].wait()
        assert wait_for(lambda: statuses()["r2"] == "lost", 5)
        # A robot that leaves cleanly says so; its logs are complete on the hub.
        robots["r1"].send_signal(signal.SIGTERM)
        assert robots["r1"].wait(10) == 0
        assert wait_for(lambda: statuses()["r1"] == "offline", 5)
        sessions = _get(base + "/api/robots/r1/logs")
        assert len(sessions) == 2  # the first session (stopped) and the one started after
        local = sorted((tmp_path / "r1").glob("*.jsonl"))
        assert len(local) == 2
        by_id = {}
        for path in local:
            first = json.loads(path.read_text().splitlines()[0])
            by_id[first["session_id"]] = path.read_bytes()
        for s in sessions:
            body = _get(f"{base}/api/robots/r1/logs/{s['session_id']}.jsonl")
            assert body == by_id[s["session_id"]]
        # The hub stops its Mosquitto on the way out.
        pid = int((data / "broker" / "mosquitto.pid").read_text())
        hub.send_signal(signal.SIGTERM)
        assert hub.wait(15) == 0
        assert wait_for(lambda: not Path(f"/proc/{pid}").exists(), 5)
    finally:
        _reap(procs, data)


def test_one_hub_per_folder_a_refused_start_changes_nothing_and_its_broker_comes_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import socket

    need_mosquitto()
    data = tmp_path / "hub"
    port, mqtt_port = free_port(), free_port()
    base = f"http://127.0.0.1:{port}"
    hub = _spawn(
        "hub", "--data", str(data), "--port", str(port), "--mqtt-port", str(mqtt_port),
        "--no-browser",
    )  # fmt: skip
    try:
        assert wait_for(lambda: _up(base), 20)
        login = (data / "hub-login.toml").read_bytes()
        pid = int((data / "broker" / "mosquitto.pid").read_text())
        # A second hub on the folder would end this one's Mosquitto: it is refused.
        other = ["--port", str(free_port()), "--mqtt-port", str(free_port()), "--no-browser"]
        assert main(["hub", "--data", str(data), *other]) == 1
        assert f"a hub already runs on {data} (pid {hub.pid})" in capsys.readouterr().err
        assert Path(f"/proc/{pid}").exists() and not _zombie(pid)
        assert (data / "hub-login.toml").read_bytes() == login
        # The hub's own Mosquitto dies under it: the hub starts it again.
        os.kill(pid, signal.SIGKILL)
        assert wait_for(
            lambda: int((data / "broker" / "mosquitto.pid").read_text() or 0) not in (0, pid), 10
        )
        assert wait_for(lambda: _post_ok(base + "/api/stop-all"), 15)
        hub.send_signal(signal.SIGTERM)
        assert hub.wait(15) == 0
        # Its Mosquitto dies and cannot come back (its port was taken meanwhile): the hub
        # stops with a failure, for systemd's Restart=on-failure and for scripts.
        hub = _spawn(
            "hub", "--data", str(data), "--port", str(port), "--mqtt-port", str(mqtt_port),
            "--no-browser",
        )  # fmt: skip
        assert wait_for(lambda: _up(base), 20)
        pid = int((data / "broker" / "mosquitto.pid").read_text())
        hub.send_signal(signal.SIGSTOP)  # its watch cannot restart Mosquitto before we bind
        os.kill(pid, signal.SIGKILL)
        with socket.socket() as squatter:
            squatter.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            assert wait_for(lambda: _bound(squatter, mqtt_port), 10)
            squatter.listen()
            hub.send_signal(signal.SIGCONT)
            assert hub.wait(20) == 1
        assert hub.stderr is not None and b"is already taken" in hub.stderr.read()
        # A start refused for a taken port leaves the folder as it was (the robots' and
        # the fleet's broker address is read from hub-login.toml).
        with socket.socket() as taken:
            taken.bind(("127.0.0.1", 0))
            taken.listen()
            busy = str(taken.getsockname()[1])
            assert main(["hub", "--data", str(data), "--port", busy, "--no-browser"]) == 1
            assert main(["hub", "--data", str(data), "--mqtt-port", busy, "--no-browser",
                         "--port", str(free_port())]) == 1  # fmt: skip
        assert (data / "hub-login.toml").read_bytes() == login
        with pytest.raises(SystemExit):
            main(["hub", "--data", str(data), "--mqtt-port", "99999"])
        assert "not a port number 1-65535" in capsys.readouterr().err
    finally:
        _reap([hub], data)


def _bound(sock: Any, port: int) -> bool:
    try:
        sock.bind(("127.0.0.1", port))
    except OSError:
        return False
    return True


def _post_ok(url: str) -> bool:
    try:
        _post(url)
        return True
    except OSError:
        return False


def test_a_hub_that_was_killed_leaves_no_broker_behind_the_next_start(tmp_path: Path) -> None:
    need_mosquitto()
    from yolo_robot.hub.broker import BrokerSettings

    data = tmp_path / "hub"
    first = Broker(data, BrokerSettings(port=free_port()))
    first.start()
    orphan = first.pid
    first.process = None  # its hub died: nobody will stop it
    second = Broker(data, BrokerSettings(port=first.settings.port))
    try:
        second.start()  # same port: it would be taken if the orphan still ran
        assert second.pid != orphan
        assert wait_for(lambda: not Path(f"/proc/{orphan}").exists() or _zombie(orphan), 5)
    finally:
        second.stop()


def _zombie(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def _up(base: str) -> bool:
    try:
        _get(base + "/api/robots")
        return True
    except OSError:
        return False


def test_login_defaults() -> None:
    assert HubLogin("mqtt://h:1", "r", "p").source == "<login>"


def test_the_engine_and_the_cli_do_not_load_paho() -> None:
    code = (
        "import sys, yolo_robot, yolo_robot.session, yolo_robot.apps.cli as c; c.build_parser(); "
        "import yolo_robot.hub.robot, yolo_robot.hub.collector; "
        "print(sorted(m for m in sys.modules if m.startswith('paho')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_fleet_simulate_starts_robots_with_their_own_logins(
    hub: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    collector = hub.collector()
    code = main(
        ["fleet", "simulate", "--robots", "2", "--data", str(hub.data), "--broker", hub.url,
         "--detach"]
    )  # fmt: skip
    out = capsys.readouterr().out
    pids = [int(line.split(" pid ")[1]) for line in out.splitlines() if " pid " in line]
    try:
        assert code == 0 and len(pids) == 2
        assert sorted((hub.data / "robots").glob("sim*.toml")) == [
            hub.data / "robots" / "sim01.toml",
            hub.data / "robots" / "sim02.toml",
        ]
        assert wait_for(
            lambda: (
                {r["name"]: r["status"] for r in collector.robots_list()}
                == {"sim01": "online", "sim02": "online"}
            ),
            30,
        )
    finally:
        for pid in pids:
            os.kill(pid, signal.SIGTERM)
        for pid in pids:
            assert wait_for(lambda p=pid: not _alive(p), 15)
    assert wait_for(lambda: all(r["status"] == "offline" for r in collector.robots_list()))
    # Stopped by SIGTERM: each said its session ended before leaving; none shows running.
    assert {r["name"]: r["session_status"] for r in collector.robots_list()} == {
        "sim01": "ended",
        "sim02": "ended",
    }


def _alive(pid: int) -> bool:
    try:
        waited, _ = os.waitpid(pid, os.WNOHANG)
    except ChildProcessError:
        return False
    return waited == 0


def test_a_broker_on_every_interface_gives_robots_the_machines_address(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Not 127.0.0.1: on a robot that is the robot itself. (192.0.2.x: never contacted.)"""
    from yolo_robot.apps.hub_cli import join_hint
    from yolo_robot.hub.broker import BrokerSettings, hub_login

    monkeypatch.setattr(hub_broker, "lan_address", lambda: "192.0.2.7")
    data = tmp_path / "hub"
    everywhere = Broker(data, BrokerSettings(port=18830, bind="0.0.0.0"))
    assert everywhere.url == "mqtt://127.0.0.1:18830"  # the hub itself: loopback
    assert everywhere.robots_url() == "mqtt://192.0.2.7:18830"
    assert Broker(data, BrokerSettings(port=1, bind="::")).robots_url() == "mqtt://192.0.2.7:1"
    assert Broker(data, BrokerSettings(port=1)).robots_url() == "mqtt://127.0.0.1:1"
    assert Broker(data, BrokerSettings(port=1, bind="10.1.2.3")).robots_url() == "mqtt://10.1.2.3:1"
    hub_login(data, everywhere.url, everywhere.robots_url())
    assert load_login(data / "hub-login.toml").url == "mqtt://127.0.0.1:18830"
    assert main(["hub", "add-robot", "r02", "--data", str(data)]) == 0
    assert load_login(data / "robots" / "r02.toml").url == "mqtt://192.0.2.7:18830"
    out = capsys.readouterr().out
    # The hub's line names the same address and the file add-robot really writes.
    hint = join_hint(data, everywhere.robots_url())
    assert "mqtt://192.0.2.7:18830" in hint and str(data / "robots" / "NAME.toml") in hint
    # One place to put the login on the robot, said alike by the file and both outputs.
    comment = (data / "robots" / "r02.toml").read_text().splitlines()[0]
    for text in (comment, out, hint):
        assert "/etc/yolo-robot/hub.toml" in text
        assert "/etc/yolo-robot/r02.toml" not in text and "NAME.toml`" not in text
    # No network address found: add-robot refuses and asks for --url.
    monkeypatch.setattr(hub_broker, "lan_address", lambda: None)
    assert everywhere.robots_url() == ""
    hub_login(data, everywhere.url, everywhere.robots_url())
    assert main(["hub", "add-robot", "r03", "--data", str(data)]) == 1
    assert "--url" in capsys.readouterr().err
    assert not (data / "robots" / "r03.toml").exists()
    assert "--url" in join_hint(data, "")
    url = "mqtt://192.0.2.8:1883"
    assert main(["hub", "add-robot", "r03", "--data", str(data), "--url", url]) == 0
    assert load_login(data / "robots" / "r03.toml").url == url


def test_lan_address_is_never_loopback(monkeypatch: pytest.MonkeyPatch) -> None:
    """Only the kernel's route lookup and the host name; both stubbed here (no network)."""

    class Udp:
        def __init__(self, host: str) -> None:
            self.host = host

        def __enter__(self) -> Udp:
            return self

        def __exit__(self, *exc: object) -> None:
            return None

        def connect(self, addr: object) -> None:
            if not self.host:
                raise OSError("Network is unreachable")

        def getsockname(self) -> tuple[str, int]:
            return (self.host, 5000)

    def names(*a: object, **k: object) -> list[tuple[object, ...]]:
        return [(2, 2, 17, "", ("127.0.1.1", 0)), (2, 2, 17, "", ("192.0.2.9", 0))]

    monkeypatch.setattr(hub_broker.socket, "getaddrinfo", names)
    monkeypatch.setattr(hub_broker.socket, "socket", lambda *a: Udp("192.0.2.5"))
    assert hub_broker.lan_address() == "192.0.2.5"
    monkeypatch.setattr(hub_broker.socket, "socket", lambda *a: Udp("127.0.0.1"))
    assert hub_broker.lan_address() == "192.0.2.9"  # a loopback route: the host name's
    monkeypatch.setattr(hub_broker.socket, "socket", lambda *a: Udp(""))
    assert hub_broker.lan_address() == "192.0.2.9"
    only_loopback = [(2, 2, 17, "", ("127.0.1.1", 0))]
    monkeypatch.setattr(hub_broker.socket, "getaddrinfo", lambda *a, **k: only_loopback)
    assert hub_broker.lan_address() is None


def test_a_fleet_that_cannot_start_whole_leaves_nothing_running(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from yolo_robot.apps import hub_cli

    data = tmp_path / "hub"
    started: list[subprocess.Popen[bytes]] = []

    def fleet_process(cmd: list[str], env: Any = None) -> subprocess.Popen[bytes]:
        # every login exists before the first robot starts
        assert sorted(p.name for p in (data / "robots").glob("*.toml")) == [
            "sim01.toml",
            "sim02.toml",
            "sim03.toml",
        ]
        if len(started) == 2:
            raise OSError("no more processes")
        started.append(subprocess.Popen(["sleep", "60"]))
        return started[-1]

    monkeypatch.setattr(hub_cli, "fleet_process", fleet_process)
    with pytest.raises(OSError, match="no more processes"):
        hub_cli.spawn_fleet(data, 3, url="mqtt://127.0.0.1:1")
    assert len(started) == 2 and [p.poll() for p in started] == [-signal.SIGTERM] * 2


@pytest.mark.parametrize("detach", [True, False])
def test_a_fleet_whose_robots_all_die_says_so_and_fails(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    detach: bool,
) -> None:
    from yolo_robot.apps import hub_cli

    codes = iter(["raise SystemExit(3)", "import os; os.kill(os.getpid(), 9)"])
    monkeypatch.setattr(
        hub_cli,
        "fleet_process",
        lambda cmd, env=None: subprocess.Popen([sys.executable, "-c", next(codes)]),
    )
    before = signal.getsignal(signal.SIGTERM)
    args = ["fleet", "simulate", "--robots", "2", "--data", str(tmp_path / "hub")]
    args += ["--broker", "mqtt://127.0.0.1:1"] + (["--detach"] if detach else [])
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "sim01 (pid " in err and "sim02 (pid " in err
    assert ") exited with code 3" in err and ") was killed by SIGKILL" in err
    assert "all 2 simulated robots exited: none plays" in err
    assert signal.getsignal(signal.SIGTERM) is before


def test_a_misspelt_character_or_scenario_starts_no_fleet(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = tmp_path / "hub"
    base = ["fleet", "simulate", "--robots", "2", "--data", str(data), "--broker", "mqtt://h:1"]
    assert main([*base, "--character", "mikey"]) != 0
    assert "no such character" in capsys.readouterr().err
    assert main([*base, "--scenario", "footbal"]) != 0
    assert "no such scenario" in capsys.readouterr().err
    assert not (data / "robots").exists()


def test_logins_that_cannot_work_are_said_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yolo_robot.hub.broker import hub_login

    data = tmp_path / "hub"
    assert main(["hub", "add-robot", "r01", "--data", str(data)]) == 0
    err = capsys.readouterr().err
    assert "points at mqtt://127.0.0.1:1883, which only a robot simulated on this laptop" in err
    assert f"(no hub has started on {data})" in err
    assert main(["hub", "add-robot", "r02", "--data", str(data), "--url", "mqtt://h:1"]) == 0
    assert capsys.readouterr().err == ""
    hub_login(data, "mqtt://127.0.0.1:1")
    assert main(["run", "--body", "sim", "--hub-credentials", str(data / "hub-login.toml")]) != 0
    assert "this is the hub's own login, not a robot's" in capsys.readouterr().err


def test_one_copy_of_a_robot_per_login_and_a_fleet_keeps_existing_logins(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A second `fleet simulate` on a folder started a second copy of each robot: the two
    threw each other off the broker every second. And a login whose URL differed from the
    fleet's was reset (a new password), locking out a robot that held a copy."""
    from yolo_robot.apps import hub_cli
    from yolo_robot.hub.broker import LoginLock, add_robot

    data = tmp_path / "hub"
    kept = add_robot(data, "sim01", "mqtt://192.0.2.9:1883").read_bytes()
    add_robot(data, "sim02", "mqtt://127.0.0.1:1")
    commands: list[list[str]] = []

    def fleet_process(cmd: list[str], env: Any = None) -> subprocess.Popen[bytes]:
        commands.append(cmd)
        return subprocess.Popen(["true"])

    monkeypatch.setattr(hub_cli, "fleet_process", fleet_process)
    playing = LoginLock(data / "robots" / "sim02.toml", "sim02")
    playing.acquire()  # sim02 plays already (another fleet, here this test)
    try:
        with pytest.raises(HubError, match=r"sim02 already play from .* stop them first"):
            hub_cli.spawn_fleet(data, 3, url="mqtt://127.0.0.1:1")
        assert commands == [] and not (data / "robots" / "sim03.toml").exists()
        # and `run` refuses to be a second sim02
        login = str(data / "robots" / "sim02.toml")
        assert main(["run", "--body", "sim", "--hub-credentials", login]) != 0
        assert "robot sim02 already plays with" in capsys.readouterr().err
    finally:
        playing.release()
    for _, p in hub_cli.spawn_fleet(data, 3, url="mqtt://127.0.0.1:1"):
        p.wait()
    assert (data / "robots" / "sim01.toml").read_bytes() == kept  # same password, same URL
    assert commands[0][-2:] == ["--hub", "mqtt://127.0.0.1:1"]  # told the fleet's broker
    assert "--hub" not in commands[1] and "--hub" not in commands[2]


def test_ctrl_c_during_a_fleets_start_stops_it_and_prints_no_traceback(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from yolo_robot.apps import hub_cli

    started: list[subprocess.Popen[bytes]] = []

    def fleet_process(cmd: list[str], env: Any = None) -> subprocess.Popen[bytes]:
        started.append(subprocess.Popen(["sleep", "60"]))
        return started[-1]

    def interrupted(self: Any) -> bool:  # Ctrl-C while the fleet settles
        raise KeyboardInterrupt

    monkeypatch.setattr(hub_cli, "fleet_process", fleet_process)
    monkeypatch.setattr(hub_cli._FleetWatch, "check", interrupted)
    args = ["fleet", "simulate", "--robots", "2", "--data", str(tmp_path), "--detach"]
    assert main([*args, "--broker", "mqtt://127.0.0.1:1"]) == 130
    assert capsys.readouterr().err.strip().endswith("yolo-robot: interrupted")
    assert [p.poll() for p in started] == [-signal.SIGTERM] * 2  # none left running
