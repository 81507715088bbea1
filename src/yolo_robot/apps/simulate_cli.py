"""Commands that need no robot: ``simulate``, ``characters``, ``check``, ``scenarios``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: Extensions of ``simulate`` registered by other command modules (e.g. the study options
#: of research_cli): each is called with the parsed arguments before the log is opened (it
#: may set ``args.log``) and returns keyword arguments for ``Session``; a "metadata" dict
#: is merged into the session header instead of replacing it.
SESSION_HOOKS: list[Callable[[argparse.Namespace], dict[str, Any]]] = []
#: The study options (research_cli adds them to the parsers); commands that hand over to
#: ``cmd_simulate`` with their own Namespace copy these so the hooks still see them.
STUDY_OPTIONS: tuple[str, ...] = (
    "participant",
    "condition",
    "experimenter",
    "study_mode",
    "sync",
    "fsync",
)


def register(sub: Any) -> None:
    p = sub.add_parser(
        "simulate",
        help="run one story session on the simulated body",
        description="Run a character through a scripted story on the simulated "
        "body, printing what happens.",
    )
    p.add_argument(
        "--character",
        "-c",
        default="exuberant",
        help="a shipped character name or a .toml file (default: exuberant)",
    )
    p.add_argument(
        "--scenario",
        "-s",
        default="football",
        help="a shipped scenario name or a .toml file (default: football)",
    )
    p.add_argument("--seed", type=int, default=None, help="random seed (default: random, logged)")
    p.add_argument("--log", default=None, help="write the JSON Lines session log here")
    p.add_argument(
        "--log-dir",
        default=None,
        help="write the log into this folder (in study mode: DIR/<participant>/)",
    )
    p.add_argument(
        "--realtime",
        action="store_true",
        help="run on the real clock at the control rate instead of virtual time",
    )
    p.add_argument("--rate", type=float, default=50.0, help="control rate in Hz (default 50)")
    p.add_argument("--quiet", "-q", action="store_true", help="print only the summary")
    p.add_argument("--shapes-model", default=None, help="a shape model made by 'shapes train'")
    p.set_defaults(func=cmd_simulate)

    c = sub.add_parser(
        "characters",
        help="list the shipped characters",
        description="List the characters that come with yolo-robot, one a line: the name "
        "to give to --character, and what the character is like.",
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

    for name in list_characters():
        ch = find_character(name)
        print(f"{name:12s}  {ch.description}")
    return 0


def cmd_scenarios(args: argparse.Namespace) -> int:
    from yolo_robot.scenario import find_scenario, list_scenarios

    for name in list_scenarios():
        sc = find_scenario(name)
        print(f"{name:12s}  {sc.description}")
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
        f"{args.file}: valid — {ch.name}, story of {total:g} min, "
        f"{len(ch.social.behaviours)} social behaviour(s)"
    )
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    import random

    from yolo_robot.body.sim import SimBody, SimWorld
    from yolo_robot.characters import find_character
    from yolo_robot.clock import RealClock, VirtualClock
    from yolo_robot.log import EventPrinter, SessionLog
    from yolo_robot.scenario import find_scenario
    from yolo_robot.session import Session, session_log_name
    from yolo_robot.shapes import load_recognizer

    character = find_character(args.character)
    scenario = find_scenario(args.scenario)
    recognizer = load_recognizer(args.shapes_model)
    seed = args.seed if args.seed is not None else random.SystemRandom().randrange(2**31)
    world = SimWorld(scenario.child_actions(random.Random(seed)))
    extra: dict[str, Any] = {}
    metadata: dict[str, Any] = {"scenario": scenario.name}
    for hook in SESSION_HOOKS:
        options = hook(args)
        metadata.update(options.pop("metadata", {}))
        extra.update(options)
    log_dir = getattr(args, "log_dir", None)
    if args.log is None and log_dir:
        args.log = str(Path(log_dir) / session_log_name(character.name, seed))
    log = SessionLog(args.log, fsync=bool(getattr(args, "log_fsync", False)))
    out = StdoutLines()
    if not args.quiet:
        log.listeners.append(EventPrinter(out))
    story = character.creativity.total_seconds
    session = Session(
        character=character,
        body=SimBody(world),
        clock=RealClock() if args.realtime else VirtualClock(),
        recognizer=recognizer,
        seed=seed,
        rate=args.rate,
        log=log,
        max_seconds=scenario.last_time + story + 600.0,
        handle_signals=True,
        metadata=metadata,
        **extra,
    )
    print(
        f"yolo-robot: {character.name} with scenario '{scenario.name}', seed {seed}, "
        f"{'real' if args.realtime else 'virtual'} time",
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
    if args.realtime:
        t = result.timing
        print(
            f"control loop: {t.ticks} ticks at {args.rate:g} Hz, lateness p50 "
            f"{t.p50_late_ms:.2f} ms, p99 {t.p99_late_ms:.2f} ms, max {t.max_late_ms:.2f} ms, "
            f"skipped {t.skipped}, CPU {100 * t.cpu_share:.1f} % of one core"
        )
    return 0 if result.reason == "story_end" else 1
