"""The installed unit is unprivileged and sandboxed: systemd's own rating says "OK" or better.

``systemd-analyze security --offline=yes`` rates the unit file as systemd would run it
(0 = fully locked down, 10 = UNSAFE; 4.0 or less is "OK"). The unit at 18659b8 rated 9.6.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from yolo_robot.apps import service

PY = ("/home/pi/yolo-robot/.venv/bin/python3", "-m", "yolo_robot.apps.cli")


def _rating(root: Path) -> tuple[float, str]:
    analyze = shutil.which("systemd-analyze")
    if analyze is None:
        pytest.skip("systemd-analyze is not installed (apt-get install -y systemd)")
    out = subprocess.run(
        [analyze, "security", "--offline=yes", f"--root={root}", service.UNIT_NAME],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    m = re.search(r"Overall exposure level for \S+: ([0-9.]+) (\w+)", out.stdout)
    assert m is not None, out.stdout + out.stderr
    return float(m.group(1)), m.group(2)


def test_the_installed_unit_rates_ok(tmp_path: Path) -> None:
    spec = service.ServiceSpec(command=PY, character="mickey")
    service.install(spec, root=tmp_path)
    level, word = _rating(tmp_path)
    print(f"systemd-analyze security: {level} {word}")
    assert level <= 4.0 and word in ("OK", "SAFE"), (level, word)


def test_the_opt_in_privileged_unit_is_still_sandboxed(tmp_path: Path) -> None:
    """Root with /dev/mem (rpi_ws281x on GPIO 12 of a Pi 1-4): only that capability."""
    spec = service.ServiceSpec(command=PY, privileged=True)
    service.install(spec, root=tmp_path)
    text = service.unit_path(tmp_path).read_text()
    assert "User=root" in text and "CapabilityBoundingSet=CAP_SYS_RAWIO" in text.splitlines()
    assert not (tmp_path / service.SYSUSERS_PATH).exists()
    level, word = _rating(tmp_path)
    print(f"systemd-analyze security (--privileged): {level} {word}")
    assert level <= 4.0, (level, word)


def test_its_own_user_in_its_devices_groups_only(tmp_path: Path) -> None:
    service.install(service.ServiceSpec(command=PY), root=tmp_path)
    users = (tmp_path / service.SYSUSERS_PATH).read_text().splitlines()
    assert users[1:] == [
        'u yolo-robot - "YOLO robot" /var/lib/yolo-robot',
        "m yolo-robot gpio",
        "m yolo-robot input",
        "m yolo-robot spi",
    ]
    lines = service.unit_path(tmp_path).read_text().splitlines()
    for line in (
        "User=yolo-robot",
        "Group=yolo-robot",
        "SupplementaryGroups=gpio input spi",
        "CapabilityBoundingSet=",
        "NoNewPrivileges=yes",
        "ProtectSystem=strict",
        "ProtectHome=tmpfs",
        "PrivateTmp=yes",
        "DevicePolicy=closed",
        "RestrictAddressFamilies=AF_UNIX AF_INET AF_INET6",
        "SystemCallFilter=@system-service",
    ):
        assert line in lines, line
    assert service.uninstall(root=tmp_path)
    assert not (tmp_path / service.SYSUSERS_PATH).exists()


def test_it_writes_only_to_the_log_and_characters_folders(tmp_path: Path) -> None:
    """ProtectSystem=strict makes everything read only but these (and the runtime
    directory, a tmpfs systemd removes at stop); no ReadWritePaths= widens it."""
    spec = service.ServiceSpec(command=PY, character="/home/pi/my-characters/me.toml")
    lines = service.unit_text(spec).splitlines()
    writable = sorted(
        line
        for line in lines
        if line.split("=")[0]
        in (
            "LogsDirectory",
            "StateDirectory",
            "RuntimeDirectory",
            "ReadWritePaths",
            "CacheDirectory",
        )
    )
    assert writable == [
        "LogsDirectory=yolo-robot",
        "RuntimeDirectory=yolo-robot",
        "StateDirectory=yolo-robot/characters",
    ]
    assert f"Environment=YOLO_ROBOT_CHARACTERS_DIR={service.CHARACTERS_DIR}" in lines
    assert service.CHARACTERS_DIR == "/var/lib/yolo-robot/characters"
    assert any("--log-dir /var/log/yolo-robot " in line for line in lines if "ExecStart=" in line)
    # What it runs from a home directory is bound back in, read only.
    binds = [line for line in lines if line.startswith("BindReadOnlyPaths=")]
    assert "BindReadOnlyPaths=/home/pi/yolo-robot/.venv" in binds
    assert "BindReadOnlyPaths=/home/pi/my-characters/me.toml" in binds
