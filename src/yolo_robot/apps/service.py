"""Autostart on power-up: the systemd unit, written as a pure function of its settings.

The unit runs the character with ``Restart=on-failure`` and, after the main process ends
for any reason (a clean end, ``systemctl stop``, a crash, even SIGKILL), runs
``yolo-robot stop-motors`` (``ExecStopPost``), which claims the motor pins again, drives
them to 0, leaves them pulled down and blanks the lights: lgpio's PWM is a thread of the
process, so a process that dies mid-PWM leaves a pin at whatever level it had, and this is
the only code that is sure to run after it. ``Type=notify`` with ``WatchdogSec=`` catches a
loop that hangs without dying (see :mod:`yolo_robot.apps.sdnotify`).
"""

from __future__ import annotations

import shlex
import subprocess
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from yolo_robot.errors import ServiceError

__all__ = [
    "UNIT_NAME",
    "ServiceError",
    "ServiceSpec",
    "install",
    "status",
    "uninstall",
    "unit_text",
]

UNIT_NAME = "yolo-robot.service"
UNIT_DIR = Path("etc/systemd/system")

Runner = Callable[[Sequence[str]], int]


@dataclass(frozen=True, slots=True)
class ServiceSpec:
    """What the unit runs; ``command`` is how to call yolo-robot (absolute, no PATH)."""

    command: tuple[str, ...] = (sys.executable, "-m", "yolo_robot.apps.cli")
    character: str | None = None
    config: str | None = None
    user: str = "root"
    log_dir: str = "/var/log/yolo-robot"
    #: systemd kills a control loop that has not pinged for this long (it pings every
    #: tick, at most every third of it); the in-process watchdog stops wheels in 0.2 s.
    watchdog_sec: float = 1.0
    restart_sec: float = 2.0
    #: Until READY=1: imports, config, opening the body (slow on a Pi Zero 2 at boot).
    start_timeout_sec: float = 90.0
    #: For the main process to end after SIGTERM, and for ``stop-motors`` afterwards.
    stop_timeout_sec: float = 15.0


def _quote(arg: str) -> str:
    """One argument as systemd's command-line parser reads it (specifiers escaped)."""
    if any(c in arg for c in "\n\r\x00"):
        raise ServiceError(f"cannot put {arg!r} on a systemd command line")
    arg = arg.replace("%", "%%")
    if arg and all(c.isalnum() or c in "/._-+=:,@" for c in arg):
        return arg
    return '"' + arg.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _line(args: Sequence[str]) -> str:
    return " ".join(_quote(a) for a in args)


def unit_text(spec: ServiceSpec) -> str:
    """The unit file's text; the same spec always gives the same text."""
    if not spec.command or not Path(spec.command[0]).is_absolute():
        raise ServiceError(f"the command must start with an absolute path, got {spec.command!r}")
    config = ["--config", spec.config] if spec.config else []
    run = [*spec.command, "run", "--body", "pi", "--log-dir", spec.log_dir, *config]
    if spec.character:
        run += ["--character", spec.character]
    # The stop's own small entry point when the command is the module (fewer imports).
    if tuple(spec.command[1:]) == ("-m", "yolo_robot.apps.cli"):
        stop = [spec.command[0], "-m", "yolo_robot.apps.stop_motors", *config]
    else:
        stop = [*spec.command, "stop-motors", *config]
    what = spec.character or "the default character"
    return f"""\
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
WatchdogSec={spec.watchdog_sec:g}
User={spec.user}
# lgpio makes its notify FIFO (.lgd-nfy*) in its working directory: one the user owns.
RuntimeDirectory=yolo-robot
WorkingDirectory=/run/yolo-robot
Environment=LG_WD=/run/yolo-robot
ExecStart={_line(run)}
ExecStopPost={_line(stop)}
Restart=on-failure
RestartSec={spec.restart_sec:g}
TimeoutStartSec={spec.start_timeout_sec:g}
KillSignal=SIGTERM
# Also the limit for ExecStopPost: stop-motors must get to start on a Pi Zero 2.
TimeoutStopSec={spec.stop_timeout_sec:g}
Environment=PYTHONUNBUFFERED=1
LogsDirectory=yolo-robot

[Install]
WantedBy=multi-user.target
"""


def _systemctl(args: Sequence[str]) -> int:
    return subprocess.run(["systemctl", *args], check=False).returncode


def unit_path(root: Path = Path("/")) -> Path:
    return root / UNIT_DIR / UNIT_NAME


def install(
    spec: ServiceSpec, *, root: Path = Path("/"), run: Runner = _systemctl, start: bool = True
) -> Path:
    """Write the unit; on the real root also reload systemd and enable (and start) it."""
    path = unit_path(root)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(unit_text(spec), encoding="utf-8")
    except PermissionError as exc:
        raise ServiceError(f"cannot write {path}: permission denied (use sudo)") from exc
    if root == Path("/"):
        for args in (["daemon-reload"], ["enable", *(["--now"] if start else []), UNIT_NAME]):
            if run(args) != 0:
                raise ServiceError(f"systemctl {shlex.join(args)} failed")
    return path


def uninstall(*, root: Path = Path("/"), run: Runner = _systemctl) -> bool:
    """Stop, disable and remove the unit; False if it was not installed."""
    path = unit_path(root)
    if not path.exists():
        return False
    if root == Path("/"):
        run(["disable", "--now", UNIT_NAME])
    try:
        path.unlink()
    except PermissionError as exc:
        raise ServiceError(f"cannot remove {path}: permission denied (use sudo)") from exc
    if root == Path("/"):
        run(["daemon-reload"])
    return True


def status(*, root: Path = Path("/"), run: Runner = _systemctl) -> int:
    """0 when installed (and, on the real root, what systemd says about it)."""
    path = unit_path(root)
    if not path.exists():
        print(f"{UNIT_NAME} is not installed ({path} does not exist)")
        return 3
    print(f"{UNIT_NAME} is installed at {path}")
    if root == Path("/"):
        run(["status", "--no-pager", UNIT_NAME])
    return 0
