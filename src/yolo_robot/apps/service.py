"""Autostart on power-up: the systemd unit, written as a pure function of its settings.

The unit runs the character with ``Restart=on-failure`` and, after the main process ends
for any reason (a clean end, ``systemctl stop``, a crash, even SIGKILL), runs
``yolo-robot stop-motors`` (``ExecStopPost``), which claims the motor pins again, drives
them to 0, leaves them pulled down and blanks the lights: lgpio's PWM is a thread of the
process, so a process that dies mid-PWM leaves a pin at whatever level it had, and this is
the only code that is sure to run after it. ``Type=notify`` with ``WatchdogSec=`` catches a
loop that hangs without dying (see `yolo_robot.apps.sdnotify`).

It runs as its own system user (declared in ``/etc/sysusers.d/yolo-robot.conf``), in the
groups of its devices only (gpio, input, spi), in systemd's sandbox: the file system read
only but for the log folder and the characters folder (and its runtime directory), no
home directories, no capabilities, a system-call filter, local networks only.
``systemd-analyze security`` rates it "OK" (tests/pi/test_service_security.py). A robot
whose jewel is wired to GPIO 12 on a Pi 1-4 needs rpi_ws281x's /dev/mem: ``--privileged``
runs it as root with CAP_SYS_RAWIO and /dev/mem, opt-in (docs/robot.md).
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
    "sysusers_text",
    "uninstall",
    "unit_text",
]

UNIT_NAME = "yolo-robot.service"
UNIT_DIR = Path("etc/systemd/system")
#: The service's own user, declared for systemd-sysusers.
SERVICE_USER = "yolo-robot"
SYSUSERS_PATH = Path("etc/sysusers.d/yolo-robot.conf")
#: The groups of the devices the robot opens: /dev/gpiochip*, /dev/input/event*, /dev/spidev*.
DEVICE_GROUPS = ("gpio", "input", "spi")
#: Where the character designer saves characters (the service may write there).
CHARACTERS_DIR = "/var/lib/yolo-robot/characters"
LOG_DIR = "/var/log/yolo-robot"
#: Home directories are hidden from the service (ProtectHome=tmpfs); what it must run
#: from there (a venv and checkout under /home/pi) is bound back in, read only.
_HOMES = (Path("/home"), Path("/root"), Path("/run/user"))

Runner = Callable[[Sequence[str]], int]


@dataclass(frozen=True, slots=True)
class ServiceSpec:
    """What the unit runs; ``command`` is how to call yolo-robot (absolute, no PATH)."""

    command: tuple[str, ...] = (sys.executable, "-m", "yolo_robot.apps.cli")
    character: str | None = None
    config: str | None = None
    user: str = SERVICE_USER
    log_dir: str = LOG_DIR
    #: Run as root with /dev/mem (rpi_ws281x, a jewel on GPIO 12 of a Pi 1-4): opt-in.
    privileged: bool = False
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


def _in_home(path: Path) -> bool:
    return any(path == home or home in path.parents for home in _HOMES)


#: Folders the service cannot see: PrivateTmp= gives it its own, empty /tmp and /var/tmp
#: (and what is there is gone at the next boot).
_PRIVATE_TMP = (Path("/tmp"), Path("/var/tmp"))


def _check_visible(spec: ServiceSpec) -> None:
    """Refuse a character or config file under /tmp: the service would not find it."""
    for what, given in (("character", spec.character), ("config", spec.config)):
        if not given or not Path(given).is_absolute():
            continue
        path = Path(given)
        for tmp in (t for t in _PRIVATE_TMP if t == path or t in path.parents):
            raise ServiceError(
                f"the {what} {given} is under {tmp}, which the service cannot see "
                f"(PrivateTmp=yes gives it an empty {tmp} of its own, and /tmp is emptied at "
                f"boot): copy it to /etc/yolo-robot/ or {CHARACTERS_DIR}/ and install with "
                "that path"
            )


def _read_only_binds(spec: ServiceSpec) -> list[str]:
    """What the service runs from inside a home directory: the venv, the package's source
    (an editable install), the config and character files."""
    import yolo_robot

    wanted = [Path(spec.command[0]).parent.parent, Path(yolo_robot.__file__).parents[1]]
    wanted += [Path(p) for p in (spec.config, spec.character) if p and Path(p).is_absolute()]
    binds: list[Path] = []
    for path in wanted:
        if _in_home(path) and not any(b == path or b in path.parents for b in binds):
            binds = [b for b in binds if path not in b.parents] + [path]
    return [str(b) for b in binds]


def _sandbox(spec: ServiceSpec) -> str:
    """The hardening lines: what the robot may touch, and nothing else."""
    binds = _read_only_binds(spec)
    if spec.privileged:
        who = """\
# Privileged (--privileged): rpi_ws281x drives the jewel on a data pin of a Pi 1-4 through
# /dev/mem and the firmware mailbox (/dev/vcio), which needs root and CAP_SYS_RAWIO.
User=root
CapabilityBoundingSet=CAP_SYS_RAWIO
DeviceAllow=/dev/mem rw
DeviceAllow=/dev/vcio rw
"""
    else:
        who = f"""\
# Its own system user (/etc/sysusers.d/yolo-robot.conf), in its devices' groups only.
User={spec.user}
Group={spec.user}
SupplementaryGroups={" ".join(DEVICE_GROUPS)}
CapabilityBoundingSet=
"""
    return f"""\
{who}AmbientCapabilities=
NoNewPrivileges=yes
# Read only but for the log folder, the characters folder and the runtime directory.
ProtectSystem=strict
LogsDirectory=yolo-robot
StateDirectory=yolo-robot/characters
Environment=YOLO_ROBOT_CHARACTERS_DIR={CHARACTERS_DIR}
ProtectHome=tmpfs
{"".join(f"BindReadOnlyPaths={_quote(b)}{chr(10)}" for b in binds)}PrivateTmp=yes
PrivateMounts=yes
PrivateIPC=yes
RemoveIPC=yes
UMask=0027
# The devices: GPIO chips, input (the optical sensor), SPI (the jewel; the Pi 5's PIO for
# lights.driver = "pin"); nothing else.
DevicePolicy=closed
DeviceAllow=char-gpiochip rw
DeviceAllow=char-input rw
DeviceAllow=char-spi rw
DeviceAllow=/dev/pio0 rw
ProtectKernelTunables=yes
ProtectKernelModules=yes
ProtectKernelLogs=yes
ProtectControlGroups=yes
ProtectClock=yes
ProtectHostname=yes
ProtectProc=invisible
LockPersonality=yes
MemoryDenyWriteExecute=yes
RestrictRealtime=yes
RestrictSUIDSGID=yes
RestrictNamespaces=yes
SystemCallArchitectures=native
SystemCallFilter=@system-service
SystemCallFilter=~@privileged @resources
# A refused call fails (EPERM) rather than killing the robot mid-story.
SystemCallErrorNumber=EPERM
# The classroom hub and the web panel: local sockets and the local networks only.
RestrictAddressFamilies=AF_UNIX AF_INET AF_INET6
IPAddressDeny=any
IPAddressAllow=localhost link-local multicast 10.0.0.0/8 172.16.0.0/12 192.168.0.0/16
"""


def sysusers_text(spec: ServiceSpec) -> str:
    """The service user for systemd-sysusers: a system user in its devices' groups."""
    groups = "".join(f"m {spec.user} {g}\n" for g in DEVICE_GROUPS)
    return (
        "# Written by `yolo-robot service install`: the robot service's own user.\n"
        f'u {spec.user} - "YOLO robot" /var/lib/yolo-robot\n{groups}'
    )


def unit_text(spec: ServiceSpec) -> str:
    """The unit file's text; the same spec always gives the same text."""
    if not spec.command or not Path(spec.command[0]).is_absolute():
        raise ServiceError(f"the command must start with an absolute path, got {spec.command!r}")
    _check_visible(spec)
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
{_sandbox(spec)}\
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
    users = root / SYSUSERS_PATH
    text = unit_text(spec)  # a bad spec fails before anything is written
    try:
        if not spec.privileged:
            users.parent.mkdir(parents=True, exist_ok=True)
            users.write_text(sysusers_text(spec), encoding="utf-8")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    except PermissionError as exc:
        raise ServiceError(f"cannot write {exc.filename}: permission denied (use sudo)") from exc
    if root == Path("/"):
        if (
            not spec.privileged
            and subprocess.run(["systemd-sysusers", str(users)], check=False).returncode
        ):
            raise ServiceError(f"systemd-sysusers {users} failed")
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
        (root / SYSUSERS_PATH).unlink(missing_ok=True)  # the user stays, owning its logs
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
