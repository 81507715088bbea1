"""Every number and output path a user gives is checked before work starts (``checks``).

Each case used to be a traceback, a hang or a silent acceptance (issue 25).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from yolo_robot.apps.cli import main
from yolo_robot.characters import CreativityProfile, PhaseProfile
from yolo_robot.errors import CharacterError


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's usage error
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out + err


@pytest.fixture
def log(tmp_path: Path) -> Path:
    assert main(["simulate", "-q", "--seed", "1", "--log", str(tmp_path / "s.jsonl")]) == 0
    return tmp_path / "s.jsonl"


_PHASES = "".join(
    f"[creativity.{p}]\nminutes = {m}\n"
    for p, m in (("rising_action", 50.0), ("climax", 50.0), ("falling_action", 21.0))
)
_LONG_PART = (
    '[general.hello]\nblink = { kind = "instant", color = "red", repetitions = 7201, '
    "seconds = 1.0 }\n"
)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            _PHASES,
            "creativity: the story lasts 121 minutes (the three phases together): at most 120",
        ),
        (
            _LONG_PART,
            "general.hello.blink: 7201 repetitions of 1 s last longer than the longest story "
            "(7200 s)",
        ),
    ],
)
def test_check_refuses_a_story_or_a_behaviour_longer_than_two_hours(
    body: str, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    long = tmp_path / "long.toml"
    long.write_text(f'name = "Long"\n{body}', encoding="utf-8")
    code, out = _run(["check", str(long)], capsys)
    assert code == 1 and f"{long}: {message}" in out


def test_python_characters_have_the_same_story_limit() -> None:
    with pytest.raises(CharacterError, match="the story lasts 180 minutes"):
        CreativityProfile(*(PhaseProfile(minutes=60.0) for _ in range(3)))
    assert CreativityProfile(*(PhaseProfile(minutes=40.0) for _ in range(3))).total_seconds == 7200


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["simulate", "-q", "--rate", "1e-300"],
            "argument --rate: must be a rate in Hz from 1 to 1000",
        ),
        (
            ["simulate", "-q", "--rate", "5000"],
            "argument --rate: must be a rate in Hz from 1 to 1000",
        ),
        (["simulate", "-q", "--seed", "1" + "0" * 30], "argument --seed: must be a seed from"),
        (["replay", "x.jsonl", "--speed", "1e-300"], "argument --speed: must be a replay speed"),
        (
            ["export", "x.jsonl", "--to", "csv", "--sync-marks", "-5", "-1"],
            "argument --sync-marks: must be a time in the video in seconds from 0",
        ),
        (["run", "--hub-group", "bad/+#"], "argument --hub-group: group name 'bad/+#': use 1-32"),
        (
            ["fleet", "simulate", "--robots", "100000"],
            "argument --robots: must be a number of robots from 1 to 200",
        ),
        (
            ["simulate", "-q", "--log", "/dev/full"],
            "argument --log: /dev/full: is not a regular file",
        ),
        (
            ["simulate", "-q", "--log-dir", "/dev/full"],
            "argument --log-dir: /dev/full: is not a folder",
        ),
        (["report", "x.jsonl", "--out", "/dev/full"], "argument --out: /dev/full: is not a folder"),
    ],
)
def test_out_of_range_options_are_usage_errors(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, err = _run(argv, capsys)
    assert code in (1, 2) and message in err  # usage errors: 2 (argparse) or 1


def test_output_paths_are_refused_before_any_work(
    log: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "videos"
    folder.mkdir()
    cases = [
        (["export", str(log), "--to", "csv", "--out", str(log)], f"--out {log}: is not a folder"),
        (
            ["export", str(log), "--to", "elan", "--video", str(folder)],
            f"--video {folder}: is a folder",
        ),
        (["report", str(log), "--out", str(log)], f"argument --out: {log}: is not a folder"),
        (["simulate", "-q", "--log", str(folder)], f"argument --log: {folder}: is a folder"),
        (
            ["shapes", "train", "--synthetic", "1", "--out", str(folder)],
            "is a folder: give a file name",
        ),
    ]
    before = sorted(tmp_path.rglob("*"))
    for argv, message in cases:
        code, err = _run(argv, capsys)
        assert code in (1, 2) and message in err, (argv, err)
    assert sorted(tmp_path.rglob("*")) == before
    model = tmp_path / "m.npz"
    model.write_bytes(b"mine")
    code, err = _run(["shapes", "train", "--synthetic", "1", "--out", str(model)], capsys)
    assert code == 1 and f"{model}: exists; not replacing it (use --force)" in err
    assert model.read_bytes() == b"mine"


def test_an_unwritable_file_found_only_while_writing_is_said_not_raised(
    log: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def full(*args: object, **kw: object) -> Path:
        raise OSError(28, "No space left on device", str(tmp_path / "r" / "report.html"))

    monkeypatch.setattr("yolo_robot.research.report.write_report", full)
    code, err = _run(["report", str(log), "--out", str(tmp_path / "r")], capsys)
    assert code == 1
    assert f"yolo-robot: error: {tmp_path / 'r' / 'report.html'}: No space left on device" in err


def test_hostile_names_and_credentials_are_clear_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, err = _run(["simulate", "-q", "--character", "x" * 300], capsys)
    assert code == 1 and "no such character" in err
    binary = tmp_path / "login.toml"
    binary.write_bytes(bytes(range(256)))
    code, err = _run(["run", "--body", "sim", "--hub-credentials", str(binary)], capsys)
    assert code == 1 and f"{binary}: cannot read the hub credentials: not UTF-8 text" in err
