from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from yolo_robot.apps.cli import main


def test_characters_lists_the_shipped_ones(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["characters"]) == 0
    names = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert names == [
        "aloof",
        "barbie",
        "bugs-bunny",
        "exuberant",
        "genie",
        "harmonious",
        "hello-world",
        "mickey",
        "neutral",
    ]


def test_check_accepts_a_valid_file_and_rejects_a_bad_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    good = tmp_path / "ok.toml"
    good.write_text('name = "Ok"\n[general.hello]\nblink = { kind = "instant", color = "red" }\n')
    assert main(["check", str(good)]) == 0
    bad = tmp_path / "mickey.toml"
    bad.write_text('name = "M"\n[[social.behaviours]]\nmove = { shape = "loop" }\n')
    assert main(["check", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "mickey.toml: social.behaviours[0].move.shape: 'loop' is not one of" in err
    assert "1 problem(s); the character was not loaded." in err


def test_simulate_runs_the_story_to_its_end_and_writes_the_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "s.jsonl"
    assert (
        main(
            [
                "simulate",
                "--character",
                "mickey",
                "--scenario",
                "football",
                "--seed",
                "3",
                "--log",
                str(log),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "▶ hello: hello" in out and "session ended: story_end" in out
    records = [json.loads(x) for x in log.read_text().splitlines()]
    assert records[0]["seed"] == 3 and records[-1]["reason"] == "story_end"


def test_simulate_reports_bad_input_clearly(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "s.toml"
    bad.write_text('[[actions]]\nat = 1\ndo = "wave"\n')
    assert main(["simulate", "--scenario", str(bad)]) == 1
    assert (
        "s.toml: actions[0].do: 'wave' is not one of hold, drag, release" in capsys.readouterr().err
    )


def test_the_console_script_starts_and_exits_quietly_into_a_closed_pipe() -> None:
    proc = subprocess.run(
        f"{sys.executable} -m yolo_robot.apps.cli simulate --seed 1 | head -2",
        shell=True,
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.stdout.count("\n") == 2
    assert "Traceback" not in proc.stderr


def test_the_engine_and_the_cli_start_without_numpy_or_hardware_libraries() -> None:
    code = (
        "import sys, yolo_robot, yolo_robot.session, yolo_robot.apps.cli as c; c.build_parser(); "
        "heavy = {'numpy', 'gpiozero', 'evdev', 'board', 'neopixel', 'starlette', 'matplotlib'}; "
        "print(sorted(heavy & set(sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
