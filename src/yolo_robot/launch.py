"""Run a character on the body the environment selects: the robot, or the simulator.

One function, :func:`interact`, used by the original API's ``Agent.interact`` and by new
scripts alike, so a script written for the robot runs unchanged in the simulator and in
tests. The environment chooses:

============================  ===================================================================
``YOLO_ROBOT_BODY``           ``pi`` or ``sim``; default ``pi`` when the robot's hardware is
                              detected, else ``sim`` (with one line saying so)
``YOLO_ROBOT_CLOCK``          ``real`` or ``virtual``; default ``real`` on the robot, ``virtual``
                              in the simulator (the Pi always runs in real time)
``YOLO_ROBOT_SCENARIO``       the simulated child's script: a shipped name or a ``.toml`` file
                              (default ``football``); ignored on the robot
``YOLO_ROBOT_SEED``           the random seed (default: random, and logged)
``YOLO_ROBOT_LOG``            the JSON Lines session log; default none in the simulator, a
                              ``logs/…jsonl`` file on the robot (researchers always get one)
``YOLO_ROBOT_QUIET``          ``1`` prints only the first and last line, not every event
============================  ===================================================================

Explicit arguments win over the environment.
"""

from __future__ import annotations

import importlib
import os
import random
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from yolo_robot.body.base import Body
from yolo_robot.characters.model import Character
from yolo_robot.clock import Clock, RealClock, VirtualClock
from yolo_robot.errors import ConfigError, HardwareError
from yolo_robot.hooks import Hooks
from yolo_robot.scenario import Scenario
from yolo_robot.shapes.base import Point, Recognition, Recognizer
from yolo_robot.vocab import Shape

if TYPE_CHECKING:
    from yolo_robot.body.sim import SimWorld
    from yolo_robot.session import Session, SessionResult

__all__ = ["EnvSettings", "Interaction", "Simulation", "env_settings", "interact", "simulate"]

BODIES = ("pi", "sim")
CLOCKS = ("real", "virtual")
DEFAULT_SCENARIO = "football"

Say = Callable[[str], None]


def _stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


@dataclass(frozen=True)
class EnvSettings:
    """What the environment asked for, checked: body kind, clock kind, scenario, seed, log."""

    body: str
    clock: str
    scenario: str | None
    seed: int
    log: str | None
    quiet: bool


def _pi_module() -> Any | None:
    """The Pi drivers, imported only now (they are absent on most machines)."""
    try:
        return importlib.import_module("yolo_robot.body.pi")
    except ImportError:
        return None


def _hardware_detected(module: Any | None) -> tuple[bool, str]:
    """(robot found?, what was found, in words)."""
    if module is None or not hasattr(module, "detect"):
        return False, "the robot's drivers are not installed"
    try:
        found = module.detect()
        return bool(found.ok), str(found.summary()) if hasattr(found, "summary") else ""
    except Exception as exc:  # noqa: BLE001 - detection must never stop a simulated run
        return False, f"hardware detection failed: {exc}"


def env_settings(env: Mapping[str, str] | None = None, say: Say = _stderr) -> EnvSettings:
    """Read and check the ``YOLO_ROBOT_*`` variables; every problem is reported at once."""
    env = os.environ if env is None else env
    problems: list[str] = []
    body = env.get("YOLO_ROBOT_BODY", "").strip().lower()
    if body and body not in BODIES:
        problems.append(f"YOLO_ROBOT_BODY: {body!r} is not one of {', '.join(BODIES)}")
    clock = env.get("YOLO_ROBOT_CLOCK", "").strip().lower()
    if clock and clock not in CLOCKS:
        problems.append(f"YOLO_ROBOT_CLOCK: {clock!r} is not one of {', '.join(CLOCKS)}")
    seed_text = env.get("YOLO_ROBOT_SEED", "").strip()
    seed = random.SystemRandom().randrange(2**31)
    if seed_text:
        try:
            seed = int(seed_text)
        except ValueError:
            problems.append(f"YOLO_ROBOT_SEED: {seed_text!r} is not a whole number")
    if problems:
        raise ConfigError("environment", problems)
    if not body:
        found, summary = _hardware_detected(_pi_module())
        if found:
            body = "pi"
        else:
            body = "sim"
            say(f"yolo-robot: {summary or 'no robot hardware found'}; running in the simulator")
    if not clock:
        clock = "real" if body == "pi" else "virtual"
    if body == "pi" and clock == "virtual":
        raise ConfigError("environment", ["YOLO_ROBOT_CLOCK: the robot runs in real time only"])
    scenario = env.get("YOLO_ROBOT_SCENARIO", "").strip() or None
    if body == "sim" and scenario is None:
        scenario = DEFAULT_SCENARIO
    if body == "pi" and scenario is not None:
        say("yolo-robot: YOLO_ROBOT_SCENARIO is ignored on the robot (a real child plays)")
        scenario = None
    log = env.get("YOLO_ROBOT_LOG", "").strip() or None
    quiet = env.get("YOLO_ROBOT_QUIET", "").strip().lower() in ("1", "true", "yes")
    return EnvSettings(body, clock, scenario, seed, log, quiet)


class ScriptedShapes(Recognizer):
    """Stands in for a recogniser in the simulator: answers with the shape the simulated
    child meant to draw (the scenario's latest drag), so stories can be tested before a
    trained shape model is installed. Never used on the robot.
    """

    def __init__(self, drags: Sequence[tuple[float, Shape]], now: Callable[[], float]) -> None:
        self.drags = sorted(drags, key=lambda d: d[0])
        self.now = now

    def classify(self, points: Sequence[Point]) -> Recognition:
        t = self.now()
        shape = Shape.NONE
        for at, s in self.drags:
            if at <= t + 1e-9:
                shape = s
        return Recognition(shape, 1.0 if shape is not Shape.NONE else 0.0)


@dataclass
class Interaction:
    """What :func:`interact` ran: the result, the session (its log records) and, in the
    simulator, the world (the robot's trail and light history)."""

    result: SessionResult
    session: Session
    world: SimWorld | None


@dataclass
class Simulation(Interaction):
    """What :func:`simulate` ran; there is always a simulated world."""

    world: SimWorld


def interact(
    character: Character,
    *,
    hooks: Hooks | None = None,
    body: Body | None = None,
    clock: Clock | None = None,
    recognizer: Recognizer | None = None,
    scenario: Scenario | str | None = None,
    env: Mapping[str, str] | None = None,
    say: Say | None = None,
    handle_signals: bool = True,
) -> Interaction:
    """Run ``character`` through one story on the selected body; return when it ends.

    Blocks until the story ends (in virtual time with a scenario: as soon as it is
    played), Ctrl-C, or SIGTERM; every way out stops the wheels and turns the lights off.
    ``scenario`` (a :class:`~yolo_robot.scenario.Scenario`, a name or a file) overrides
    ``YOLO_ROBOT_SCENARIO``; ``env`` replaces ``os.environ``.
    """
    from yolo_robot.log import SessionLog, format_event
    from yolo_robot.session import Session, default_log_name
    from yolo_robot.shapes import load_recognizer

    out: Say = say or (lambda line: print(line, flush=True))
    sel = env_settings(env, _stderr if say is None else out)
    world: SimWorld | None = None
    max_seconds: float | None = None
    metadata: dict[str, Any] = {"entry": "interact"}
    if recognizer is None:
        recognizer = load_recognizer()
    if body is None and sel.body == "pi":
        body = _build_pi_body()
    elif body is None:
        from yolo_robot.body.sim import SimBody, SimWorld
        from yolo_robot.scenario import find_scenario

        if not isinstance(scenario, Scenario):
            scenario = find_scenario(scenario or sel.scenario or DEFAULT_SCENARIO)
        world = SimWorld(scenario.child_actions(random.Random(sel.seed)))
        body = SimBody(world)
        metadata["scenario"] = scenario.name
        max_seconds = scenario.last_time + character.creativity.total_seconds + 600.0
        if recognizer is None:
            sim_world = world
            drags = [(a.at, a.shape) for a in scenario.actions if a.shape is not None]
            recognizer = ScriptedShapes(drags, lambda: sim_world.now)
            metadata["recognizer"] = "scripted"
            out("yolo-robot: no shape model installed; the simulated child's shapes stand in")
    if clock is None:
        clock = RealClock() if sel.clock == "real" else VirtualClock()
    if max_seconds is None and clock.name == "virtual":
        # no scripted child to end it: never spin forever in virtual time
        max_seconds = character.creativity.total_seconds + 600.0
    log_path = sel.log
    if log_path is None and sel.body == "pi":
        log_path = default_log_name(character.name, sel.seed)
    log = SessionLog(log_path)
    if not sel.quiet:
        log.listeners.append(lambda r: out(format_event(r)))
    session = Session(
        character=character,
        body=body,
        clock=clock,
        recognizer=recognizer,
        seed=sel.seed,
        log=log,
        max_seconds=max_seconds,
        handle_signals=handle_signals,
        metadata=metadata,
        hooks=hooks,
    )
    out(
        f"yolo-robot: {character.name} on the {body.name} body, {clock.name} time, "
        f"seed {sel.seed}" + (f", scenario {metadata['scenario']}" if world is not None else "")
    )
    result = session.run()
    out(
        f"yolo-robot: session ended ({result.reason}) after {result.seconds:.2f} s"
        + (f"; log in {log_path}" if log_path else "")
    )
    return Interaction(result, session, world)


def _build_pi_body() -> Body:
    module = _pi_module()
    if module is None:
        raise HardwareError(
            "YOLO_ROBOT_BODY=pi but the robot's drivers are not installed "
            "(pip install 'yolo-robot[pi]')"
        )
    try:
        config = importlib.import_module("yolo_robot.body.config").load_config(None)
    except ImportError:
        config = None  # the drivers' own defaults (the original's wiring)
    built: Body = module.build_pi_body(config)
    return built


def simulate(
    character: Character,
    scenario: Scenario | str = DEFAULT_SCENARIO,
    *,
    seed: int = 0,
    hooks: Hooks | None = None,
    recognizer: Recognizer | None = None,
    log: str | None = None,
    quiet: bool = True,
) -> Simulation:
    """Play ``character`` in the simulator, in virtual time, whatever the environment says.

    The quickest way to try a character from Python or a notebook: it returns in about a
    second with the session (``.session.log.records``) and the world (``.world.trail``).
    """
    env = {
        "YOLO_ROBOT_BODY": "sim",
        "YOLO_ROBOT_CLOCK": "virtual",
        "YOLO_ROBOT_SEED": str(seed),
        "YOLO_ROBOT_QUIET": "1" if quiet else "",
        "YOLO_ROBOT_LOG": log or "",
    }
    lines: list[str] = []
    ran = interact(
        character,
        hooks=hooks,
        recognizer=recognizer,
        scenario=scenario,
        env=env,
        say=lines.append if quiet else None,
        handle_signals=False,
    )
    assert ran.world is not None  # the environment above selects the simulator
    return Simulation(ran.result, ran.session, ran.world)
