"""The ``yolo-robot`` command: a thin dispatcher over one module per command group.

Each module in ``COMMAND_MODULES`` has ``register(subparsers)`` that adds its sub-commands
with ``set_defaults(func=...)``; a command's function takes the parsed arguments and returns
the exit code. The options several commands share are declared once, as argparse parents,
in `yolo_robot.apps.options`; no module edits another's parser. Modules import their
heavy dependencies inside those functions and the package root is lazy, so that
``yolo-robot --help`` imports no engine module and stays fast on a Raspberry Pi Zero 2
(``benchmarks/cli_import.py`` measures it).
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from yolo_robot import __version__
from yolo_robot.checks import escape
from yolo_robot.errors import YoloError

COMMAND_MODULES: tuple[str, ...] = (
    "yolo_robot.apps.simulate_cli",
    "yolo_robot.apps.robot_cli",
    "yolo_robot.apps.web_cli",
    "yolo_robot.apps.shapes_cli",
    "yolo_robot.apps.hub_cli",
    "yolo_robot.apps.research_cli",
)


class _Parser(argparse.ArgumentParser):
    """Every sub-command parser is one of these (argparse makes them of the parent's class),
    so an unknown option is refused by the sub-command it was given to, printing that
    sub-command's usage rather than the top-level one."""

    def parse_known_args(  # type: ignore[override]
        self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        parsed, extras = super().parse_known_args(args, namespace)
        if extras:
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return parsed, extras

    def error(self, message: str) -> NoReturn:
        """A value the command cannot use (``--rate 0``) exits 1, as a bad file does; a
        mistake in how the command is written (a typo, a missing argument) exits 2."""
        self.print_usage(sys.stderr)
        code = 1 if _BAD_VALUE.match(message) else 2
        self.exit(code, f"{self.prog}: error: {message}\n")


#: argparse's words for an option whose value was refused (by a ``type`` or ``choices``).
_BAD_VALUE = re.compile(r"argument [^:]+: (must be|invalid )")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """Every command's parser; with ``command``, only up to the module that registers it
    (a story's process need not import the robot's, the hub's or the studies' options)."""
    parser = _Parser(
        prog="yolo-robot",
        description="YOLO, a creativity-stimulating toy robot: simulate, run, inspect.",
    )
    parser.add_argument("--version", action="version", version=f"yolo-robot {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
        if command is not None and command in sub.choices:
            break
    _describe(parser)
    return parser


def _describe(parser: argparse.ArgumentParser) -> None:
    """A sub-command registered without a description gets its one-line help as one, so
    that ``yolo-robot COMMAND --help`` always says what COMMAND does."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help for a in action._choices_actions}
            for name, sub in action.choices.items():
                if not sub.description and helps.get(name):
                    text = str(helps[name])
                    sub.description = text[:1].upper() + text[1:] + "."
                _describe(sub)


def main(argv: Sequence[str] | None = None) -> int:
    args_in = sys.argv[1:] if argv is None else list(argv)
    if args_in[:1] == ["stop-motors"]:
        # Straight to it: the stop after a crash must not wait for every command's parser
        # (each imports its options) on a slow Pi (apps/stop_motors.py).
        from yolo_robot.apps.stop_motors import main as stop_main

        return stop_main(args_in[1:])
    parser = build_parser(args_in[0] if args_in else None)
    args = parser.parse_args(argv)
    # What was typed, for the session header (``command``): a reviewer sees the exact call.
    args.argv = list(sys.argv[1:] if argv is None else argv)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 2
    try:
        return func(args)
    except YoloError as exc:
        print(f"yolo-robot: error: {exc}", file=sys.stderr)
        return 1
    except ModuleNotFoundError as exc:
        from yolo_robot.extras import missing_extra

        missing = missing_extra(exc)
        if missing is None:
            raise
        print(f"yolo-robot: error: {missing}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        # Ctrl-C where a command does not catch it: every ``finally`` (the motors' stop,
        # the lights off, a fleet's robots) has run by now; no traceback for a person.
        print("yolo-robot: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (``| head``); exit quietly as Unix tools do.
        from yolo_robot.apps.simulate_cli import silence_stdout

        silence_stdout()
        return 141
    except OSError as exc:
        # A file the command writes or reads failed underneath it (a disk that filled up,
        # /dev/full, a drive unplugged): said with the file, never a traceback. The
        # commands check their paths before starting; this is what no check can foresee.
        filename = getattr(exc, "filename", None)
        where = f"{escape(str(filename))}: " if filename else "an input or output failed: "
        print(f"yolo-robot: error: {where}{escape(exc.strerror or str(exc))}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
