from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import pytest

from yolo_robot.apps.cli import build_parser, main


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
        "sunny",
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
    assert "00:04.000  YOLO says hello" in out and "session ended: story_end" in out
    # one plain line per event, no raw records (a path's sensor counts)
    lines = out.splitlines()
    assert all(len(line) <= 11 + 160 for line in lines)
    assert not any("dx=" in line or "[" in line for line in lines)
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
    assert proc.stderr == ""  # no traceback, no "a log listener failed" either


def test_check_takes_a_shipped_name_as_simulate_does(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "mickey"]) == 0
    assert capsys.readouterr().out.startswith("mickey: valid — Mickey, story of")
    assert main(["check", "mickeyy"]) == 1
    assert "mickeyy: no such character: use one of aloof, barbie" in capsys.readouterr().err


def test_check_names_the_path_as_given(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "chars").mkdir()
    (tmp_path / "chars" / "bad.toml").write_text('name = "B"\n[general.hello]\nmove = 3\n')
    assert main(["check", "./chars/bad.toml"]) == 1
    assert capsys.readouterr().err.startswith("./chars/bad.toml: general.hello.move")
    assert main(["check", "chars/missing.toml"]) == 1
    assert "chars/missing.toml: cannot read file" in capsys.readouterr().err


def test_a_typo_in_an_option_prints_that_subcommands_usage(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["simulate", "--chracter", "mickey"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: yolo-robot simulate [-h] [--character CHARACTER]")
    assert "yolo-robot simulate: error: unrecognized arguments: --chracter mickey" in err
    with pytest.raises(SystemExit):
        main(["service", "install", "--usr", "pi"])
    assert "usage: yolo-robot service install [-h]" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["check", "characters", "scenarios", "report", "replay"])
def test_every_subcommand_says_what_it_does_and_what_its_arguments_are(
    command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from yolo_robot.apps.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    p = sub.choices[command]
    assert p.description and len(p.description) > 40, command
    helpless = [a.dest for a in p._actions if not a.help]
    assert helpless == [], f"{command}: arguments without help: {helpless}"


def test_the_cli_parser_imports_no_engine_module() -> None:
    """``yolo-robot --help`` builds the parser only: the package root is lazy and every
    command module imports what it runs inside the command."""
    code = (
        "import sys, yolo_robot.apps.cli as c; c.build_parser(); "
        "engine = ('yolo_robot.planner', 'yolo_robot.session', 'yolo_robot.behaviors', "
        "'yolo_robot.characters', 'yolo_robot.body', 'yolo_robot.launch', 'yolo_robot.log'); "
        "print(sorted(m for m in sys.modules if m.startswith(engine)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_a_command_imports_the_command_modules_only_up_to_its_own(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """``yolo-robot simulate`` (the first module's) does not import the later ones; a
    later command, help and an unknown command still see every command."""
    code = (
        "import sys, yolo_robot.apps.cli as c; p = c.build_parser('simulate'); "
        "print(sorted(m for m in c.COMMAND_MODULES if m in sys.modules)); "
        "c.build_parser('hub').parse_args(['hub', '--help'])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded, *help_lines = out.stdout.splitlines()
    assert loaded == "['yolo_robot.apps.simulate_cli']"
    assert "usage: yolo-robot hub" in help_lines[0]
    with pytest.raises(SystemExit):
        main(["no-such-command"])
    assert "'hub'" in capsys.readouterr().err  # the error lists every command
    commands = {
        name
        for a in build_parser()._actions
        if isinstance(a, argparse._SubParsersAction)
        for name in a.choices
    }
    assert {"simulate", "run", "sim", "shapes", "hub", "report"} <= commands


def test_the_package_root_names_resolve_lazily_and_match_all() -> None:
    import yolo_robot

    assert set(yolo_robot.__all__) - {"__version__"} == set(yolo_robot._LAZY)
    for name in yolo_robot.__all__:
        assert getattr(yolo_robot, name) is not None, name
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        yolo_robot.nope  # noqa: B018


def test_the_engine_and_the_cli_start_without_numpy_or_hardware_libraries() -> None:
    code = (
        "import sys, yolo_robot, yolo_robot.session, yolo_robot.apps.cli as c; c.build_parser(); "
        "heavy = {'numpy', 'gpiozero', 'evdev', 'board', 'neopixel', 'starlette', 'matplotlib'}; "
        "print(sorted(heavy & set(sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_command_says_what_it_does_in_its_help() -> None:
    """``yolo-robot COMMAND --help`` (and each sub-command's) has a description."""
    from yolo_robot.apps.cli import build_parser

    missing: list[str] = []

    def walk(parser: argparse.ArgumentParser, path: str) -> None:
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    if not (sub.description or "").strip():
                        missing.append(f"{path} {name}".strip())
                    walk(sub, f"{path} {name}")

    walk(build_parser(), "")
    assert missing == []
    parser = build_parser()
    (top,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert top.choices["shapes"].description == (
        "Train, evaluate, classify and record movement shapes."
    )


@pytest.mark.parametrize("value", ["0", "-5", "1e9", "abc"])
def test_a_value_the_command_cannot_use_exits_1_naming_the_option(
    value: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["simulate", "--rate", value])
    assert exit_info.value.code == 1
    assert "yolo-robot simulate: error: argument --rate: must be a rate in Hz" in (
        capsys.readouterr().err
    )
