"""The robot commands: service unit, stop-motors, run (on mock pins and the sim fallback)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any, ClassVar

import pytest

from yolo_robot.apps import service
from yolo_robot.apps.cli import main
from yolo_robot.apps.robot_cli import cmd_run, cmd_stop_motors
from yolo_robot.body.pi import Detection, build_pi_body
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels, motor_pins_zero
from yolo_robot.clock import Clock, VirtualClock
from yolo_robot.log import read_log

PY = ("/opt/yolo/.venv/bin/python3", "-m", "yolo_robot.apps.cli")


EXPECTED_UNIT = """\
# Written by `yolo-robot service install`; remove with `yolo-robot service uninstall`.
[Unit]
Description=YOLO robot: {what}
After=local-fs.target systemd-udevd.service
# Keep trying however often it fails (a slow boot: /dev/pio0 or the sensor come late).
StartLimitIntervalSec=0

[Service]
# READY=1 once the body is open; WATCHDOG=1 from the control loop's own ticks. A loop that
# hangs for WatchdogSec is killed (SIGABRT) and restarted; ExecStopPost stops the motors.
Type=notify
NotifyAccess=main
WatchdogSec=1
{sandbox}# lgpio makes its notify FIFO (.lgd-nfy*) in its working directory: one the user owns.
RuntimeDirectory=yolo-robot
WorkingDirectory=/run/yolo-robot
Environment=LG_WD=/run/yolo-robot
ExecStart=/opt/yolo/.venv/bin/python3 -m yolo_robot.apps.cli run --body pi --log-dir \
/var/log/yolo-robot{run_args}
ExecStopPost=/opt/yolo/.venv/bin/python3 -m yolo_robot.apps.stop_motors{stop_args}
Restart=on-failure
RestartSec=2
TimeoutStartSec=90
KillSignal=SIGTERM
# Also the limit for ExecStopPost: stop-motors must get to start on a Pi Zero 2.
TimeoutStopSec=15
Environment=PYTHONUNBUFFERED=1

[Install]
WantedBy=multi-user.target
"""


def test_unit_text() -> None:
    """Line by line what systemd gets, with a character and config and without them."""
    spec = service.ServiceSpec(command=PY, character="mickey", config="/etc/yolo-robot/robot.toml")
    text = service.unit_text(spec)
    # The sandbox's lines are checked in test_service_security.py (and by systemd-analyze).
    sandbox = service._sandbox(spec)
    assert sandbox.startswith("# Its own system user") and sandbox.endswith("\n")
    assert (
        text.splitlines()
        == EXPECTED_UNIT.format(
            sandbox=sandbox,
            what="mickey",
            run_args=" --config /etc/yolo-robot/robot.toml --character mickey",
            stop_args=" --config /etc/yolo-robot/robot.toml",
        ).splitlines()
    )
    bare = service.unit_text(service.ServiceSpec(command=PY))
    assert (
        bare.splitlines()
        == EXPECTED_UNIT.format(
            sandbox=sandbox, what="the default character", run_args="", stop_args=""
        ).splitlines()
    )
    assert bare.endswith("\n")


def test_unit_quotes_odd_arguments() -> None:
    text = service.unit_text(service.ServiceSpec(command=PY, character='/home/pi/my "100%".toml'))
    assert '--character "/home/pi/my \\"100%%\\".toml"' in text
    with pytest.raises(service.ServiceError):
        service.unit_text(service.ServiceSpec(command=PY, character="a\nb"))
    with pytest.raises(service.ServiceError, match="absolute"):
        service.unit_text(service.ServiceSpec(command=("yolo-robot",)))


def test_install_status_uninstall_under_a_temporary_root(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    calls: list[list[str]] = []

    def run(args: Any) -> int:
        calls.append(list(args))
        return 0

    spec = service.ServiceSpec(command=PY, character="genie")
    path = service.install(spec, root=tmp_path, run=run)
    assert path == tmp_path / "etc/systemd/system/yolo-robot.service"
    assert path.read_text() == service.unit_text(spec)
    assert calls == []  # systemctl only for the real root
    assert service.status(root=tmp_path, run=run) == 0
    assert service.uninstall(root=tmp_path, run=run) and not path.exists()
    assert service.status(root=tmp_path, run=run) == 3
    assert not service.uninstall(root=tmp_path, run=run)
    assert "not installed" in capsys.readouterr().out


def test_service_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["service", "install", "--character", "mickey", "--root", str(tmp_path)]) == 0
    unit = (tmp_path / "etc/systemd/system/yolo-robot.service").read_text()
    assert "--character mickey" in unit and "ExecStopPost=" in unit
    assert main(["service", "status", "--root", str(tmp_path)]) == 0
    assert main(["service", "uninstall", "--root", str(tmp_path)]) == 0
    assert main(["service", "install", "--character", "nobody", "--root", str(tmp_path)]) == 1
    assert not (tmp_path / "etc/systemd/system/yolo-robot.service").exists()


def test_service_install_refuses_files_under_tmp(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The unit's PrivateTmp=yes hides the installer's /tmp: the robot would not start."""
    character = tmp_path / "mine.toml"
    shipped = Path(service.__file__).parents[1] / "characters" / "data" / "mickey.toml"
    character.write_bytes(shipped.read_bytes())
    root = tmp_path / "root"
    assert main(["service", "install", "--character", str(character), "--root", str(root)]) == 1
    err = capsys.readouterr().err
    assert f"the character {character} is under /tmp, which the service cannot see" in err
    assert "PrivateTmp=yes" in err and not (root / "etc/systemd/system").exists()
    config = tmp_path / "robot.toml"
    config.write_text("", encoding="utf-8")
    assert main(["service", "install", "--print", "--config", str(config)]) == 1
    assert f"the config {config} is under /tmp" in capsys.readouterr().err


def test_stop_motors_zeroes_pins_and_blanks_lights(factory: Any) -> None:
    """What ExecStopPost runs once the robot's process is gone (its pins free again)."""
    made: list[FakePixels] = []

    def strip(cfg: object) -> FakePixels:
        made.append(FakePixels(7, 4))
        made[-1].pixels = [(9, 9, 9, 9)] * 7
        return made[-1]

    args = argparse.Namespace(config=None)
    assert cmd_stop_motors(args, pin_factory=factory, pixels_factory=strip) == 0
    assert motor_pins_zero(factory)
    assert made[0].pixels[0] == (0, 0, 0, 0) and made[0].deinited


@pytest.mark.parametrize(
    "content",
    [
        b"[wheels]\npwm_pins = 3\n",  # a ConfigError
        b"[wheels]\nfrequency = 1e999999\n",  # an absurd number
        b"\xff\xfe[wheels]\n",  # not UTF-8
        b"a = " + b"[" * 100_000 + b"]" * 100_000 + b"\n",  # nested too deep for the reader
    ],
)
def test_stop_motors_stops_the_default_pins_whatever_is_wrong_with_the_config(
    factory: Any, tmp_path: Path, capfd: pytest.CaptureFixture[str], content: bytes
) -> None:
    bad = tmp_path / "robot.toml"
    bad.write_bytes(content)
    pins = {n: factory.pin(n) for n in (19, 17, 20, 26, 27, 21)}
    for pin in pins.values():  # left driven high by a dead process
        pin.function = "output"
        pin.state = 1
    args = argparse.Namespace(config=str(bad))
    code = cmd_stop_motors(args, pin_factory=factory, pixels_factory=lambda c: FakePixels(7))
    assert code == 1  # stopped, but maybe not the pins the robot uses: say so
    assert all((p.function, p.pull, p.state) == ("input", "down", 0) for p in pins.values())
    out, err = capfd.readouterr()
    assert "motors stopped (the default pins)" in out
    assert "the robot config could not be read" in err and "default pins were stopped" in err


def test_stop_motors_imports_only_what_stopping_needs() -> None:
    """The ExecStopPost entry point and ``yolo-robot stop-motors`` load neither the engine
    nor the other commands' parsers (it must start quickly on a Pi Zero 2)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from yolo_robot.apps import cli\n"
        "try:\n"
        "    cli.main(['stop-motors', '--help'])\n"
        "except SystemExit:\n"
        "    pass\n"
        "import yolo_robot.apps.stop_motors, yolo_robot.body.pi.gpio, yolo_robot.body.pi.lights\n"
        "heavy = ('yolo_robot.session', 'yolo_robot.planner', 'yolo_robot.apps.options',\n"
        "         'yolo_robot.apps.simulate_cli', 'yolo_robot.web', 'yolo_robot.body.pi.robot',\n"
        "         'yolo_robot.body.pi.optical', 'yolo_robot.characters', 'numpy')\n"
        "print([m for m in heavy if m in sys.modules])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]", out.stdout + out.stderr


def run_args(**kw: Any) -> argparse.Namespace:
    base: dict[str, Any] = dict(
        character="mickey",
        config=None,
        body="auto",
        seed=3,
        log=None,
        log_dir=None,
        rate=50.0,
        scenario="football",
        quiet=True,
        panel=False,
    )
    base.update(kw)
    return argparse.Namespace(**base)


class SteppedRealClock(Clock):
    """Stands in for the wall clock: named "real" (so the session treats it as one), but
    each wait jumps to the time asked for, so the test takes no wall-clock time."""

    name = "real"
    made: ClassVar[list[SteppedRealClock]] = []

    def __init__(self, speed: float = 1.0) -> None:
        self.speed, self.t, self.waits = speed, 0.0, 0
        SteppedRealClock.made.append(self)

    def start(self) -> None:
        self.t = 0.0

    def now(self) -> float:
        return self.t

    def wait_until(self, t: float) -> float:
        self.t, self.waits = max(self.t, t), self.waits + 1
        return 0.0


@pytest.fixture
def stepped_real_clock(monkeypatch: pytest.MonkeyPatch) -> list[SteppedRealClock]:
    from yolo_robot import clock

    SteppedRealClock.made = []
    monkeypatch.setattr(clock, "RealClock", SteppedRealClock)
    return SteppedRealClock.made


def test_run_without_a_robot_says_so_and_simulates_in_real_time(
    capsys: pytest.CaptureFixture[str], stepped_real_clock: list[SteppedRealClock]
) -> None:
    """What ``run`` promises: the robot's behaviour in real time, so the simulator it falls
    back to plays on the real clock too (every tick of the story waited for), not virtual."""
    code = cmd_run(run_args(character="hello-world"), detection=Detection(False, "Linux x86_64"))
    out = capsys.readouterr().out.splitlines()
    assert out[0] == (
        "yolo-robot: no robot hardware found (this is not a Raspberry Pi: Linux x86_64); "
        "running the simulator instead"
    )
    assert out[1].endswith(", real time")
    assert code == 0 and any("story_end" in line for line in out)
    (clock,) = stepped_real_clock
    assert clock.speed == 1.0 and clock.waits > 50 * 60  # a story of minutes, at 50 Hz
    assert any(line.startswith("control loop: ") for line in out)


def test_run_on_the_simulator_virtual_time_is_asked_for(
    capsys: pytest.CaptureFixture[str], stepped_real_clock: list[SteppedRealClock]
) -> None:
    args = run_args(character="hello-world", body="sim", virtual_time=True)
    assert cmd_run(args) == 0
    assert capsys.readouterr().out.splitlines()[0].endswith(", virtual time")
    assert stepped_real_clock == []


def test_stop_motors_help_says_what_it_does_both_ways_in(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Straight in (``yolo-robot stop-motors``) and in ``yolo-robot``'s own parser."""
    from yolo_robot.apps.cli import build_parser
    from yolo_robot.apps.stop_motors import DESCRIPTION

    with pytest.raises(SystemExit):
        main(["stop-motors", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "Set every motor pin to 0 (then pulled down) and blank the lights" in text
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    assert sub.choices["stop-motors"].description == DESCRIPTION


def test_run_on_the_robot(factory: Any, tree: FakeDeviceTree, tmp_path: Path) -> None:
    body = build_pi_body(
        pin_factory=factory,
        pixels_factory=lambda c: FakePixels(7),
        list_devices=tree.list_devices,
        open_device=tree.open_device,
    )
    code = cmd_run(
        run_args(log_dir=str(tmp_path)),
        detection=Detection(True, "Raspberry Pi 4 Model B"),
        body=body,
        clock=VirtualClock(),
        max_seconds=2.0,
    )
    assert code == 1  # ended by the time limit, not the story: not a clean end
    (log_file,) = tmp_path.glob("*-mickey-seed3.jsonl")
    records = list(read_log(log_file))
    assert records[0]["type"] == "session_start" and records[0]["body"] == "pi"
    assert records[-1]["type"] == "session_end"
    assert motor_pins_zero(factory)


def test_run_checks_the_config_before_anything_moves(tmp_path: Path) -> None:
    bad = tmp_path / "robot.toml"
    bad.write_text("[touch]\npin = 99\n")
    assert main(["run", "--body", "pi", "--config", str(bad)]) == 1


def test_run_panel_steers_the_robot_or_the_simulator(
    factory: Any, tree: FakeDeviceTree, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("starlette", reason="pip install 'yolo-robot[web]'")
    from yolo_robot.web import server
    from yolo_robot.web.controller import PanelController

    served: list[tuple[PanelController, str]] = []

    def fake_serve(controller: PanelController, **kw: Any) -> int:
        served.append((controller, kw["title"]))
        controller.shutdown()
        return 0

    monkeypatch.setattr(server, "serve_panel", fake_serve)

    def make_body() -> Any:
        return build_pi_body(
            pin_factory=factory,
            pixels_factory=lambda c: FakePixels(7),
            list_devices=tree.list_devices,
            open_device=tree.open_device,
        )

    args = run_args(panel=True, host="127.0.0.1", port=0, no_browser=True)
    assert cmd_run(args, detection=Detection(True, "Raspberry Pi 5"), make_body=make_body) == 0
    assert cmd_run(args, detection=Detection(False, "Linux x86_64")) == 0
    (robot, robot_title), (sim, sim_title) = served
    assert not robot.simulated and robot_title == "YOLO robot"
    assert sim.simulated and sim_title == "YOLO"
    assert motor_pins_zero(factory)


def test_systemd_accepts_the_unit(tmp_path: Path) -> None:
    """systemd's own parser reads every line of the unit without a complaint."""
    import shutil
    import subprocess
    import sys

    analyze = shutil.which("systemd-analyze")
    if analyze is None:
        pytest.skip("systemd-analyze is not installed (apt-get install -y systemd)")
    unit = tmp_path / service.UNIT_NAME
    spec = service.ServiceSpec(
        command=(sys.executable, "-m", "yolo_robot.apps.cli"), character="mickey", user="pi"
    )
    unit.write_text(service.unit_text(spec), encoding="utf-8")
    out = subprocess.run(
        [analyze, "verify", str(unit)], capture_output=True, text=True, check=False, timeout=60
    )
    complaints = [line for line in (out.stdout + out.stderr).splitlines() if str(unit.name) in line]
    assert out.returncode == 0 and not complaints, out.stdout + out.stderr


def test_service_install_print_shows_the_safety_lines(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["service", "install", "--print", "--user", "pi"]) == 0
    unit = capsys.readouterr().out
    for line in (
        "Type=notify",
        "NotifyAccess=main",
        "WatchdogSec=1",
        "StartLimitIntervalSec=0",
        "RuntimeDirectory=yolo-robot",
        "WorkingDirectory=/run/yolo-robot",
        "Environment=LG_WD=/run/yolo-robot",
        "TimeoutStopSec=15",
        "User=pi",
    ):
        assert line in unit.splitlines(), line
    assert any(
        line.startswith("ExecStopPost=") and "yolo_robot.apps.stop_motors" in line
        for line in unit.splitlines()
    )
