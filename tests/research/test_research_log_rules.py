"""The reader enforces docs/log-schema.md, and every command that reads logs says the same.

Each broken rule is refused with the file, the line and the rule, by ``read_log`` and by
every command (report, replay, re-run, exports, the shape tools); logs of older versions
still read.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from tests.research.research_helpers import run_session
from yolo_robot.apps.cli import main
from yolo_robot.errors import LogError
from yolo_robot.log import read_log
from yolo_robot.research.study import StudyInfo

Lines = list[dict[str, Any]]


@pytest.fixture(scope="module")
def good(tmp_path_factory: pytest.TempPathFactory) -> Lines:
    folder = tmp_path_factory.mktemp("good")
    log = run_session(
        folder,
        "football",
        seed=4,
        study=StudyInfo("P07", study_mode=True, consent_date="2026-12-01"),
    )
    return [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]


def _first(lines: Lines, **match: Any) -> int:
    return next(i for i, r in enumerate(lines) if all(r.get(k) == v for k, v in match.items()))


def _drop_header(lines: Lines) -> str:
    del lines[0]
    return f"line 1: the first event is {lines[0]['type']!r}: a log begins with its session_start"


def _second_header(lines: Lines) -> str:
    lines.insert(3, dict(lines[0]))
    return "line 4: a second session_start (the header is line 1): a log holds one session"


def _repeated_seq(lines: Lines) -> str:
    lines[5]["seq"] = lines[4]["seq"]
    return f"line 6: seq {lines[4]['seq']} repeats (line 5 has seq {lines[4]['seq']})"


def _backwards_seq(lines: Lines) -> str:
    lines[5]["seq"] = 1
    return f"line 6: seq 1 goes back (line 5 has seq {lines[4]['seq']})"


def _path_lengths(lines: Lines) -> str:
    i = _first(lines, type="path", source="touch")
    n = len(lines[i]["dt"])
    lines[i]["dx"] = lines[i]["dx"][:-1]
    return f"line {i + 1}: dt: the arrays differ in length (dt {n}, dx {n - 1}, dy {n})"


def _path_string(lines: Lines) -> str:
    i = _first(lines, type="path", source="touch")
    lines[i]["dy"][0] = "3"
    return f"line {i + 1}: dy[0]: must be a whole number from -1000000 to 1000000, got '3'"


def _path_huge(lines: Lines) -> str:
    i = _first(lines, type="path", source="touch")
    lines[i]["dt"][1] = 1e308
    return f"line {i + 1}: dt[1]: must be a whole number from 0 to 10000000000, got 1e+308"


def _wheels(lines: Lines) -> str:
    i = _first(lines, type="path", source="drive")
    lines[i]["wheels"][0] = [1, 2]
    return f"line {i + 1}: wheels: must be a list of [a, b, c] duties from -1000 to 1000"


def _duration(lines: Lines) -> str:
    i = _first(lines, type="touch_end")
    lines[i]["duration"] = -1
    return f"line {i + 1}: duration: must be a duration in seconds from 0 to 1e+07, got -1"


#: A header field given a value the reader refuses: (field, value, what it says).
HEADER_RULES: dict[str, tuple[str, Any, str]] = {
    "schema_two": (
        "schema_version",
        "two",
        "line 1: schema_version: must be a known schema_version from 1 to 2, got 'two'",
    ),
    "schema_three": (
        "schema_version",
        3,
        "line 1: schema_version: must be a known schema_version from 1 to 2, got 3",
    ),
    "rate": ("rate", 1e9, "line 1: rate: must be a rate in Hz from 1 to 1000, got 1000000000.0"),
    "seed": (
        "seed",
        "three",
        "line 1: seed: must be a seed from -9223372036854775808 to 9223372036854775807",
    ),
    "max_seconds": (
        "max_seconds",
        -5,
        "line 1: max_seconds: must be a time limit in seconds > 0 and ≤ 1e+07, got -5",
    ),
    "flashes": (
        "sync_flashes",
        [[0, 0.1], [0.2, 1e300]],
        "line 1: sync_flashes[1][1]: must be a time in seconds from 0 to 60, got 1e+300",
    ),
    "recognition": (
        "recognition",
        "guess",
        "line 1: recognition: 'guess' is not one of gesture, windows",
    ),
    "versions": (
        "versions",
        "x",
        "line 1: versions: must be the versions of the software (an object), got 'x'",
    ),
    "shapes_model": (
        "shapes_model",
        7,
        "line 1: shapes_model: must be the shape model's description (an object), got 7",
    ),
}


def _header_rule(key: str, value: Any, message: str) -> Callable[[Lines], str]:
    def breaks(lines: Lines) -> str:
        lines[0][key] = value
        return message

    return breaks


RULES: dict[str, Callable[[Lines], str]] = {
    f.__name__.lstrip("_"): f
    for f in (
        _drop_header,
        _second_header,
        _repeated_seq,
        _backwards_seq,
        _path_lengths,
        _path_string,
        _path_huge,
        _wheels,
        _duration,
    )
} | {name: _header_rule(*rule) for name, rule in HEADER_RULES.items()}


def _write(path: Path, lines: Lines) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in lines), encoding="utf-8")
    return path


@pytest.mark.parametrize("rule", list(RULES))
def test_a_broken_rule_is_refused_by_the_reader_with_file_line_and_rule(
    rule: str, good: Lines, tmp_path: Path
) -> None:
    lines = json.loads(json.dumps(good))
    expected = RULES[rule](lines)
    log = _write(tmp_path / "bad.jsonl", lines)
    with pytest.raises(LogError) as caught:
        list(read_log(log))
    assert f"{log}: {expected}" in str(caught.value)


COMMANDS: dict[str, Callable[[Path, Path], list[str]]] = {
    "report": lambda log, out: ["report", str(log), "--out", str(out / "r")],
    "replay": lambda log, out: ["replay", str(log), "--fast"],
    "rerun": lambda log, out: ["replay", str(log), "--rerun"],
    "export-csv": lambda log, out: ["export", str(log), "--to", "csv", "--out", str(out)],
    "export-bids": lambda log, out: ["export", str(log), "--to", "bids", "--out", str(out / "b")],
    "export-boris": lambda log, out: ["export", str(log), "--to", "boris", "--out", str(out)],
    "shapes-classify": lambda log, out: ["shapes", "classify", str(log), "--from-log"],
    "shapes-evaluate": lambda log, out: ["shapes", "evaluate", "--from-log", str(log)],
}


@pytest.mark.parametrize("rule", ["second_header", "backwards_seq", "path_lengths", "rate"])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_every_command_refuses_it_the_same_way_and_writes_nothing(
    command: str, rule: str, good: Lines, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    lines = json.loads(json.dumps(good))
    expected = RULES[rule](lines)
    log = _write(tmp_path / "bad.jsonl", lines)
    out = tmp_path / "out"
    out.mkdir()
    assert main(COMMANDS[command](log, out)) == 1
    err = capsys.readouterr().err
    assert f"yolo-robot: error: {log}: {expected}" in err and "Traceback" not in err
    assert list(out.rglob("*")) == []


def test_logs_of_older_versions_still_read(good: Lines, tmp_path: Path) -> None:
    """Schema 1: no seq, no wall, none of the later header fields, no path events."""
    later = {"seq", "wall", "cause", "session_id", "started_at", "software", "recognition"}
    old = [{k: v for k, v in r.items() if k not in later} for r in good if r["type"] != "path"]
    old[0]["schema_version"] = 1
    for k in ("character_toml", "shapes_model", "max_seconds", "sync_flashes", "options"):
        old[0].pop(k, None)
    log = _write(tmp_path / "old.jsonl", old)
    assert [r["type"] for r in read_log(log)] == [r["type"] for r in old]
    assert main(["report", str(log), "--out", str(tmp_path / "r")]) == 0
    assert main(["export", str(log), "--to", "csv"]) == 0


@pytest.mark.parametrize("command", ["report", "shapes-evaluate"])
def test_a_command_that_can_work_on_the_rest_says_what_it_skipped(
    command: str, good: Lines, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fine = _write(tmp_path / "fine.jsonl", good)
    lines = json.loads(json.dumps(good))
    expected = RULES["second_header"](lines)
    bad = _write(tmp_path / "bad.jsonl", lines)
    out = tmp_path / "out"
    argv = COMMANDS[command](bad, out)
    argv.insert(argv.index(str(bad)), str(fine))
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert f"yolo-robot: warning: skipped {bad}: {expected}" in err
    if command == "report":
        assert "1 session(s)" in (out / "r" / "report.html").read_text(encoding="utf-8")


def test_a_copied_log_counts_once(
    good: Lines, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The same session given twice (a log and its copy) is one session in a report."""
    one = _write(tmp_path / "day1.jsonl", good)
    copy = _write(tmp_path / "backup.jsonl", good)
    out = tmp_path / "r"
    assert main(["report", str(one), str(copy), "--out", str(out)]) == 0
    err = capsys.readouterr().err
    sid = good[0]["session_id"]
    assert f"skipped {copy}: the same session ({sid}) as {one}: a copy counts once" in err
    assert "1 session(s)" in (out / "report.html").read_text(encoding="utf-8")
