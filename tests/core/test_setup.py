"""A light set-up (issue 24): a command whose optional extra is missing names the extra, a
busy port suggests --port."""

from __future__ import annotations

import re
import socket
import sys
import tomllib
from pathlib import Path

import pytest

from yolo_robot.apps.cli import main
from yolo_robot.extras import EXTRA_LIBRARIES

REPO = Path(__file__).resolve().parents[2]


def test_each_library_is_in_the_extra_that_is_said_to_install_it() -> None:
    extras = tomllib.loads((REPO / "pyproject.toml").read_text())["project"][
        "optional-dependencies"
    ]
    for _, distribution, extra in EXTRA_LIBRARIES:
        names = {re.split(r"[<>=;\[ ]", req, maxsplit=1)[0].lower() for req in extras[extra]}
        assert distribution.lower() in names, (distribution, extra)


@pytest.mark.parametrize(
    ("missing", "argv", "extra"),
    [
        ("matplotlib", ["report", "LOG", "--out", "OUT"], "research"),
        ("starlette", ["sim", "--no-browser", "--port", "0"], "web"),
    ],
)
def test_a_missing_extra_is_named_not_a_traceback(
    missing: str,
    argv: list[str],
    extra: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    log = tmp_path / "s.jsonl"
    assert main(["simulate", "-q", "--seed", "1", "--log", str(log)]) == 0
    capsys.readouterr()
    for name in [m for m in sys.modules if m == missing or m.startswith(missing + ".")]:
        monkeypatch.delitem(sys.modules, name)
    for name in [m for m in sys.modules if m.startswith(("yolo_robot.web", "yolo_robot.research"))]:
        monkeypatch.delitem(sys.modules, name)  # imported afresh, as in a new process
    monkeypatch.setitem(sys.modules, missing, None)  # "import missing" fails, as uninstalled
    argv = [str(log) if a == "LOG" else str(tmp_path / "out") if a == "OUT" else a for a in argv]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err == (
        f"yolo-robot: error: this needs {missing}, which is not installed: it comes with the "
        f"'{extra}' extra, pip install 'yolo-robot[{extra}]'\n"
    )


def test_a_busy_port_suggests_another() -> None:
    pytest.importorskip("uvicorn", reason="pip install 'yolo-robot[web]'")
    from yolo_robot.errors import YoloError
    from yolo_robot.web.server import bind

    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen()
    port = taken.getsockname()[1]
    try:
        with pytest.raises(YoloError) as info:
            bind("127.0.0.1", port).close()
    finally:
        taken.close()
    said = str(info.value)
    assert said.startswith(f"cannot serve on 127.0.0.1:{port}: ")
    assert f"--port {port + 1}" in said and "--port 0" in said
