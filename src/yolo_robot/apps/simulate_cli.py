"""Commands that need no robot: ``simulate``, ``characters``, ``check``, ``scenarios``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yolo_robot.apps.options import (
    CHARACTER,
    ONE_SESSION,
    SESSION,
    SHAPES,
    STUDY,
    SessionOptions,
    session_options,
)
from yolo_robot.checks import escape
from yolo_robot.events import EndReason

if TYPE_CHECKING:
    from yolo_robot.characters import Character


def register(sub: Any) -> None:
    p = sub.add_parser(
        "simulate",
        help="run one story session on the simulated body",
        description="Run a character through a scripted story on the simulated "
        "body, printing what happens.",
        parents=[CHARACTER, SESSION, ONE_SESSION, SHAPES, STUDY],
    )
    p.add_argument(
        "--scenario",
        "-s",
        default="football",
        help="a shipped scenario name or a .toml file (default: football)",
    )
    p.add_argument(
        "--realtime",
        action="store_true",
        help="run on the real clock at the control rate instead of virtual time",
    )
    p.set_defaults(func=cmd_simulate)

    c = sub.add_parser(
        "characters",
        help="list the shipped characters and the robot's own",
        description="List the characters that come with yolo-robot and those in the "
        "characters folder (YOLO_ROBOT_CHARACTERS_DIR), one a line: the name to give to "
        "--character, and what the character is like.",
    )
    c.set_defaults(func=cmd_characters)

    k = sub.add_parser(
        "check",
        help="validate a character (exit 0 when valid)",
        description="Load a character as a session would and list every problem it has, "
        "each naming the file and the field. Exit 0 when it is valid, 1 when not.",
    )
    k.add_argument(
        "file",
        metavar="CHARACTER",
        help="a character file (.toml), or the name of a shipped one (e.g. mickey)",
    )
    k.set_defaults(func=cmd_check)

    s = sub.add_parser(
        "scenarios",
        help="list the shipped scenarios",
        description="List the scripted children that come with yolo-robot, one a line: "
        "the name to give to 'simulate --scenario', and what the child does.",
    )
    s.set_defaults(func=cmd_scenarios)


class StdoutLines:
    """Prints event lines; when the reader goes away (``| head``) it stops printing quietly.

    A ``BrokenPipeError`` inside a log listener would otherwise cost the listener with a
    warning; here stdout is pointed at the null device instead, the session (and its log)
    goes on to its end, and ``closed`` tells the command to exit as Unix tools do.
    """

    def __init__(self) -> None:
        self.closed = False

    def __call__(self, line: str) -> None:
        if self.closed:
            return
        try:
            print(line, flush=True)
        except BrokenPipeError:
            self.closed = True
            silence_stdout()


def silence_stdout() -> None:
    """Point stdout at the null device (what is still buffered goes nowhere, quietly)."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


def cmd_characters(args: argparse.Namespace) -> int:
    from yolo_robot.characters import find_character, list_characters
    from yolo_robot.characters.loader import characters_dir, own_characters
    from yolo_robot.errors import CharacterError

    own = own_characters()
    for name in list_characters():
        try:
            about = escape(find_character(name).description)
        except CharacterError as exc:  # a file in the robot's folder: say so, list the rest
            about = f"(invalid: {exc.problems[0] if exc.problems else exc})"
        print(f"{name:12s}  {about}" + ("  [characters folder]" if name in own else ""))
    folder = characters_dir()
    if folder is not None and not folder.is_dir():
        print(f"(the characters folder {escape(str(folder))} does not exist yet)")
    return 0


def cmd_scenarios(args: argparse.Namespace) -> int:
    from yolo_robot.scenario import find_scenario, list_scenarios

    for name in list_scenarios():
        sc = find_scenario(name)
        print(f"{name:12s}  {escape(sc.description)}")
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    from yolo_robot.characters import find_character, load_character
    from yolo_robot.errors import CharacterError

    path = Path(args.file)
    try:
        if path.suffix != ".toml" and not path.exists():
            ch = find_character(args.file)  # a shipped name, as 'simulate -c mickey' takes
        else:
            ch = load_character(args.file, label=args.file)
    except CharacterError as exc:
        print(exc, file=sys.stderr)
        print(f"{len(exc.problems)} problem(s); the character was not loaded.", file=sys.stderr)
        return 1
    total = ch.creativity.total_seconds / 60
    print(
        f"{escape(args.file)}: valid — {escape(ch.name)}, story of {total:g} min, "
        f"{len(ch.social.behaviors)} social behaviour(s)"
    )
    for line in answer_warnings(ch):
        print(f"{escape(args.file)}: warning: {line}")
    for warning in ch.warnings():
        print(f"{escape(args.file)}: warning: {warning}")
    return 0


def answer_warnings(ch: Character) -> list[str]:
    """One line per shape that gets no creative answer in some phase (the planner's rule,
    ``Character.creative_answers``): a child who draws it sees no shape in return."""
    from yolo_robot.vocab import Phase

    social = bool(ch.social.behaviors)
    lines = []
    for shape, phases in ch.unanswered():
        it = f"{shape.a_word} ({shape.value})"
        if len(phases) == len(Phase.story()):
            lines.append(
                f"{it} never gets a shape answer, only friendly moves"
                if social
                else f"{it} never gets an answer"
            )
            continue
        when = " and ".join(f"the {p.value.replace('_', ' ')}" for p in phases)
        instead = "only ever gets a friendly answer" if social else "gets no answer"
        lines.append(f"{it} {instead} in {when}")
    return lines


def event_printers(options: SessionOptions, out: StdoutLines) -> tuple[Any, ...]:
    """What a session in the terminal prints (``simulate``, ``run``): one plain line per
    event (``yolo_robot.wording``), every field with ``--verbose``, nothing with ``-q``."""
    from yolo_robot.log import EventPrinter, format_event

    if options.quiet:
        return ()
    return (EventPrinter(out, format_event if options.verbose else plain_line),)


def plain_line(record: dict[str, Any]) -> str | None:
    """An event as the terminal shows it by default: its time and its plain words."""
    from yolo_robot.log import stamp
    from yolo_robot.wording import words

    said = words(record)
    return None if said is None else f"{stamp(record.get('t', 0.0))}  {said}"


def cmd_simulate(args: argparse.Namespace) -> int:
    return simulate_session(
        session_options(args),
        scenario=args.scenario,
        realtime=args.realtime,
        shapes_model=args.shapes_model,
    )


def simulate_session(
    options: SessionOptions,
    *,
    scenario: str,
    realtime: bool = False,
    shapes_model: str | None = None,
) -> int:
    """One story on the simulated body, printed as it happens (also ``run`` without a
    robot: a study session there logs like one on the robot)."""
    from yolo_robot.characters import find_character
    from yolo_robot.clock import RealClock, VirtualClock
    from yolo_robot.launch import build_session
    from yolo_robot.scenario import find_scenario
    from yolo_robot.shapes import load_recognizer

    character = find_character(options.character)
    played = find_scenario(scenario)
    out = StdoutLines()
    session = build_session(
        options.spec(
            character,
            scenario=played,
            clock=RealClock() if realtime else VirtualClock(),
            recognizer=load_recognizer(shapes_model),
            handle_signals=True,
            log_listeners=event_printers(options, out),
        )
    )
    log = session.log
    print(
        f"yolo-robot: {escape(character.name)} with scenario '{escape(played.name)}', "
        f"seed {session.seed}, "
        f"{'real' if realtime else 'virtual'} time",
        flush=True,
    )
    result = session.run()
    if out.closed:
        raise BrokenPipeError  # the reader left (``| head``): the CLI exits quietly
    print(
        f"session ended: {result.reason} after {result.seconds:.2f} s of session time, "
        f"{result.ticks} ticks, {result.events} events"
    )
    if log.path is not None:
        print(f"log written to {log.path}")
    if realtime:
        t = result.timing
        print(
            f"control loop: {t.ticks} ticks at {options.rate:g} Hz, lateness p50 "
            f"{t.p50_late_ms:.2f} ms, p99 {t.p99_late_ms:.2f} ms, max {t.max_late_ms:.2f} ms, "
            f"skipped {t.skipped}, CPU {100 * t.cpu_share:.1f} % of one core"
        )
    return 0 if result.reason == EndReason.STORY_END else 1
