"""How a session is put together and started: one description, one builder.

`SessionSpec` says everything a session is made of (character, body, clock,
recogniser, seed, rate, log, study metadata, limits) and `build_session` turns it
into a `Session`, choosing the seed, the log's place, the
header fields, the sync flashes and the time limit the same way for every caller: the
``simulate`` and ``run`` commands, the web panel, `interact` and the classroom hub.

`interact` runs a character on the body the environment selects, used by the
original API's ``Agent.interact`` and by new scripts alike, so a script written for the
robot runs unchanged in the simulator and in tests. The environment chooses:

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
import threading
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from yolo_robot.body.base import Body
from yolo_robot.characters.model import Character
from yolo_robot.clock import Clock, RealClock, VirtualClock
from yolo_robot.errors import ConfigError, HardwareError
from yolo_robot.events import EndReason
from yolo_robot.hooks import Hooks
from yolo_robot.scenario import Scenario
from yolo_robot.session import DEFAULT_RATE, Session, SessionResult
from yolo_robot.shapes.base import Point, Recognition, Recognizer
from yolo_robot.vocab import RecognitionMode, Shape

if TYPE_CHECKING:
    from yolo_robot.behaviors.base import Behavior
    from yolo_robot.body.sim import SimBody, SimWorld
    from yolo_robot.log import Listener
    from yolo_robot.planner import Decision
    from yolo_robot.research.study import StudyInfo

__all__ = [
    "GRACE_SECONDS",
    "EnvSettings",
    "Interaction",
    "SessionSpec",
    "SessionThread",
    "Simulation",
    "build_session",
    "choose_seed",
    "env_settings",
    "interact",
    "lower_thread_priority",
    "sim_body",
    "simulate",
    "time_limit",
]

BODIES = ("pi", "sim")
CLOCKS = ("real", "virtual")
DEFAULT_SCENARIO = "football"
#: How long a bounded session may go on after the story and the simulated child's last
#: action (the goodbye, touches that interrupt it) before it is stopped as ``time_limit``.
GRACE_SECONDS = 600.0

TickListener = Callable[["Session", "Decision"], None]


@dataclass(frozen=True)
class SessionSpec:
    """Everything one session is made of; `build_session` makes the session.

    Only ``character`` is needed: the rest defaults to a simulated, virtual-time session
    with a random (logged) seed and no log file. ``body=None`` is the simulator, its child
    played from ``scenario``; a given ``scenario`` also names the session in its header
    and bounds its time. ``max_seconds="auto"`` bounds a session that has a scenario or
    runs in virtual time (`time_limit`); ``None`` never stops it on time.

    Args:
        character: the character the robot plays.
        body: the robot's body; None: the simulator, its child played from ``scenario``.
        scenario: the simulated child's script; it also names the session in its header and bounds
            its time.
        clock: the session's clock; None: virtual time (as fast as it computes).
        recognizer: the shape recogniser; None: no shapes are recognised (a touch gets a social
            answer only).
        seed: the seed of every random choice; None: a random one, logged.
        rate: control-loop ticks per second.
        log: the log file; else the study's place under ``log_dir``; else a dated name in
            ``log_dir``; else no file (the records are kept in memory all the same).
        log_dir: the folder of dated (or study) log files.
        fsync: fsync the log after every event; None: in study mode only.
        study: participant, condition, experimenter, study mode and sync flashes.
        metadata: more ``session_start`` fields (``app``, ``entry``, ``robot_config``...).
        max_seconds: the session-time limit: ``"auto"`` is `time_limit`'s; None never stops it on
            time.
        handle_signals: end the session cleanly on SIGINT/SIGTERM (the main thread only).
        session_id: the session's id; None: a new one.
        hooks: functions to call on its events (`Hooks`).
        log_listeners: called with each log record as it is written (the panel's events).
        tick_listeners: called after each tick with the session and the planner's decision.
        sync: the sync flashes as logged (a re-run); None: the study's, if it flashes.
        recognition: ``gesture`` or ``windows``; None: the character's ``general.recognition``.
    """

    character: Character
    body: Body | None = None
    scenario: Scenario | None = None
    clock: Clock | None = None
    recognizer: Recognizer | None = None
    seed: int | None = None
    rate: float = DEFAULT_RATE
    log: str | Path | None = None
    log_dir: str | Path | None = None
    fsync: bool | None = None
    study: StudyInfo | None = None
    metadata: Mapping[str, Any] = field(default_factory=dict)
    max_seconds: float | Literal["auto"] | None = "auto"
    handle_signals: bool = False
    session_id: str | None = None
    hooks: Hooks | None = None
    log_listeners: Sequence[Listener] = ()
    tick_listeners: Sequence[TickListener] = ()
    sync: Behavior | None = None
    recognition: RecognitionMode | None = None


def time_limit(character: Character, scenario: Scenario | None, clock: Clock) -> float | None:
    """The session-time limit of ``max_seconds="auto"``: the story, the scenario's last
    action and `GRACE_SECONDS`; ``None`` on a real clock with no scripted child.

    Args:
        character: the character (its story's length).
        scenario: the simulated child's script (its last action), if any.
        clock: the session's clock (a real one with no script: no limit).
    """
    if scenario is None and clock.name != "virtual":
        return None
    last = scenario.last_time if scenario is not None else 0.0
    return last + character.creativity.total_seconds + GRACE_SECONDS


def sim_body(scenario: Scenario | None, seed: int) -> SimBody:
    """The simulator with ``scenario``'s child (none: nobody plays), drawn with ``seed``.

    Args:
        scenario: the simulated child's script; None: nobody plays.
        seed: the seed the child's actions are drawn with.
    """
    from yolo_robot.body.sim import SimBody, SimWorld

    actions = [] if scenario is None else scenario.child_actions(random.Random(seed))
    return SimBody(SimWorld(actions))


def choose_seed(seed: int | None = None) -> int:
    """``seed``, or a random one when none was asked for: the one place a seed is chosen
    (it is logged, so the session can be re-run)."""
    return seed if seed is not None else random.SystemRandom().randrange(2**31)


def build_session(spec: SessionSpec) -> Session:
    """The session ``spec`` describes, ready to ``run()``; its log is not opened yet.

    Args:
        spec: what the session is made of.
    """
    from yolo_robot.log import SessionLog
    from yolo_robot.session import new_session_id, session_log_name

    character, study = spec.character, spec.study
    seed = choose_seed(spec.seed)
    session_id = spec.session_id or new_session_id()
    body = spec.body if spec.body is not None else sim_body(spec.scenario, seed)
    clock = spec.clock if spec.clock is not None else VirtualClock()
    metadata: dict[str, Any] = dict(spec.metadata)
    if spec.scenario is not None:
        from yolo_robot.provenance import scenario_setup

        metadata.update(scenario_setup(spec.scenario))
    sync = spec.sync
    if study is not None:
        metadata.update(study.header_for(character.source))
        if study.sync_on and sync is None:
            from yolo_robot.behaviors.sync import SyncFlash

            sync = SyncFlash()
    log_dir = Path(spec.log_dir) if spec.log_dir is not None else None
    log_path: str | Path | None = spec.log
    if log_path is None and study is not None:
        log_path = study.log_path(session_id, log_dir)
    if log_path is None and log_dir is not None:
        log_path = log_dir / session_log_name(character.name, seed)
    fsync = spec.fsync if spec.fsync is not None else bool(study and study.study_mode)
    log = SessionLog(log_path, fsync=fsync)
    log.listeners.extend(spec.log_listeners)
    max_seconds = spec.max_seconds
    if max_seconds == "auto":
        max_seconds = time_limit(character, spec.scenario, clock)
    session = Session(
        character=character,
        body=body,
        clock=clock,
        recognizer=spec.recognizer,
        seed=seed,
        rate=spec.rate,
        log=log,
        max_seconds=max_seconds,
        handle_signals=spec.handle_signals,
        metadata=metadata,
        session_id=session_id,
        sync=sync,
        hooks=spec.hooks,
        recognition=spec.recognition,
    )
    session.tick_listeners.extend(spec.tick_listeners)
    return session


Say = Callable[[str], None]


def _stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


@dataclass(frozen=True)
class EnvSettings:
    """What the environment asked for, checked: body kind, clock kind, scenario, seed, log.

    Args:
        body: ``pi`` or ``sim``.
        clock: ``real`` or ``virtual``.
        scenario: the simulated child's scenario (a name or a file); None on the robot.
        seed: the seed (``YOLO_ROBOT_SEED``, or a random one).
        log: the log file asked for, if any.
        quiet: print no event lines.
    """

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
    """Read and check the ``YOLO_ROBOT_*`` variables; every problem is reported at once.

    Args:
        env: the variables to read; None: ``os.environ``.
        say: where a note goes (the simulator chosen for want of a robot); stderr by default.
    """
    env = os.environ if env is None else env
    problems: list[str] = []
    body = env.get("YOLO_ROBOT_BODY", "").strip().lower()
    if body and body not in BODIES:
        problems.append(f"YOLO_ROBOT_BODY: {body!r} is not one of {', '.join(BODIES)}")
    clock = env.get("YOLO_ROBOT_CLOCK", "").strip().lower()
    if clock and clock not in CLOCKS:
        problems.append(f"YOLO_ROBOT_CLOCK: {clock!r} is not one of {', '.join(CLOCKS)}")
    seed_text = env.get("YOLO_ROBOT_SEED", "").strip()
    seed = choose_seed()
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

    Args:
        drags: (session time, shape) of each drag the simulated child makes.
        now: the session's clock, read at each ``classify``.
    """

    def __init__(self, drags: Sequence[tuple[float, Shape]], now: Callable[[], float]) -> None:
        self.drags = sorted(drags, key=lambda d: d[0])
        self.now = now

    def classify(self, points: Sequence[Point]) -> Recognition:
        """The shape of the latest drag begun by now (confidence 1), else none.

        Args:
            points: the path (not looked at: the script says what was meant).
        """
        t = self.now()
        shape = Shape.NONE
        for at, s in self.drags:
            if at <= t + 1e-9:
                shape = s
        return Recognition(shape, 1.0 if shape is not Shape.NONE else 0.0)


@dataclass
class Interaction:
    """What `interact` ran: the result, the session (its log records) and, in the
    simulator, the world (the robot's trail and light history).

    Args:
        result: how the session ended (reason, seconds).
        session: the session that ran (its log records).
        world: in the simulator, the world (the robot's trail and light history); else None.
    """

    result: SessionResult
    session: Session
    world: SimWorld | None


@dataclass
class Simulation(Interaction):
    """What `simulate` ran; there is always a simulated world.

    Args:
        result: how the session ended (reason, seconds).
        session: the session that ran (its log records).
        world: the simulated world (the robot's trail and light history).
    """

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
    ``scenario`` (a `Scenario`, a name or a file) overrides
    ``YOLO_ROBOT_SCENARIO``; ``env`` replaces ``os.environ``.

    Args:
        character: the character to play (a `Character`; `find_character` loads one by name or
            file).
        hooks: functions to call on the session's events.
        body: the body; None: the one ``YOLO_ROBOT_BODY`` selects (the robot if found).
        clock: the clock; None: the one ``YOLO_ROBOT_CLOCK`` selects.
        recognizer: the shape recogniser; None: the body's shipped model (``robot`` on the robot,
            else ``gesture``).
        scenario: the simulated child (a `Scenario`, a name or a file); overrides
            ``YOLO_ROBOT_SCENARIO``.
        env: the variables to read instead of ``os.environ``.
        say: where each event line goes; None: stdout.
        handle_signals: end cleanly on Ctrl-C and SIGTERM.
    """
    from yolo_robot.log import format_event
    from yolo_robot.session import default_log_name
    from yolo_robot.shapes import load_recognizer

    out: Say = say or (lambda line: print(line, flush=True))
    sel = env_settings(env, _stderr if say is None else out)
    metadata: dict[str, Any] = {"entry": "interact"}
    played: Scenario | None = None
    if body is None and sel.body == "pi":
        body = _build_pi_body()
    if recognizer is None:  # the body's own model (robot on the robot, else gesture)
        recognizer = load_recognizer(getattr(body, "shapes_model", None))
    if body is None:
        from yolo_robot.scenario import find_scenario

        played = (
            scenario
            if isinstance(scenario, Scenario)
            else find_scenario(scenario or sel.scenario or DEFAULT_SCENARIO)
        )
        body = sim_body(played, sel.seed)
        if recognizer is None:
            world = body.world
            drags = [(a.at, a.shape) for a in played.actions if a.shape is not None]
            recognizer = ScriptedShapes(drags, lambda: world.now)
            metadata["recognizer"] = "scripted"
            out("yolo-robot: no shape model installed; the simulated child's shapes stand in")
    if clock is None:
        clock = RealClock() if sel.clock == "real" else VirtualClock()
    log_path = sel.log
    if log_path is None and sel.body == "pi":
        log_path = default_log_name(character.name, sel.seed)
    spec = SessionSpec(
        character,
        body=body,
        scenario=played,
        clock=clock,
        recognizer=recognizer,
        seed=sel.seed,
        log=log_path,
        metadata=metadata,
        handle_signals=handle_signals,
        hooks=hooks,
        log_listeners=() if sel.quiet else (lambda r: out(format_event(r)),),
    )
    session = build_session(spec)
    world = _world_of(session)
    out(
        f"yolo-robot: {character.name} on the {body.name} body, {clock.name} time, "
        f"seed {sel.seed}" + (f", scenario {played.name}" if played is not None else "")
    )
    result = session.run()
    out(
        f"yolo-robot: session ended ({result.reason}) after {result.seconds:.2f} s"
        + (f"; log in {log_path}" if log_path else "")
    )
    return Interaction(result, session, world)


class SessionThread:
    """One session run in a daemon thread: start it, stop it from any thread, wait for it.

    ``on_end(reason)`` is called in that thread once the session has ended (its body is
    safe by then), with the session's end reason, or ``"error: …"`` if ``run`` raised.
    ``stop`` never waits: it asks the loop to end at its next tick and lets a clock that
    is holding the loop (a paused panel) go at once.

    Args:
        session: the session to run (built, not started).
        on_end: called in the thread with the end reason once the session has ended.
        name: the thread's name.
        nice: a nice value for the thread (lower priority than the page's server), if any.
    """

    def __init__(
        self,
        session: Session,
        *,
        on_end: Callable[[str], None] | None = None,
        name: str = "yolo-session",
        nice: int | None = None,
    ) -> None:
        self.session = session
        self.on_end = on_end
        #: Run the session at this (Linux, per-thread) nice value; see lower_thread_priority.
        self.nice = nice
        #: Why the session ended (None while it runs).
        self.reason: str | None = None
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)

    def _run(self) -> None:
        reason: str = EndReason.ERROR
        try:
            if self.nice is not None:
                lower_thread_priority(self.nice)
            reason = self.session.run().reason
        except Exception as exc:  # noqa: BLE001 - reported to on_end; the body is already safe
            reason = f"error: {type(exc).__name__}: {exc}"
        self.reason = reason
        if self.on_end is not None:
            self.on_end(reason)

    def start(self) -> None:
        self._thread.start()

    def stop(self, reason: str = EndReason.STOP) -> None:
        """End the session at its next tick (thread-safe, never waits).

        Args:
            reason: the end reason logged (`EndReason.STOP` by default).
        """
        self.session.request_stop(reason)
        interrupt = getattr(self.session.clock, "interrupt", None)
        if callable(interrupt):
            interrupt()

    def join(self, timeout: float | None = None) -> bool:
        """Wait for the thread (at most ``timeout`` s); True if it has ended.

        Args:
            timeout: the most seconds to wait; None: until it ends.
        """
        if self._thread.ident is not None:
            self._thread.join(timeout)
        return not self._thread.is_alive()

    @property
    def alive(self) -> bool:
        return self._thread.is_alive()


def lower_thread_priority(nice: int) -> bool:
    """Give the calling thread this nice value if that lowers its priority; False if not.

    Linux keeps a nice value per thread, so one thread of a process (a simulated robot's
    play) can yield to the others (its network thread) without a privilege: only raising
    a priority needs one. Elsewhere, or when the thread is already lower, nothing changes.
    """
    if not sys.platform.startswith("linux"):
        return False
    tid = threading.get_native_id()
    try:
        if os.getpriority(os.PRIO_PROCESS, tid) >= nice:
            return False
        os.setpriority(os.PRIO_PROCESS, tid, nice)
    except OSError:
        return False
    return True


def _world_of(session: Session) -> SimWorld | None:
    from yolo_robot.body.sim import SimBody

    return session.body.world if isinstance(session.body, SimBody) else None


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

    Args:
        character: the character to play (a `Character`; `find_character` loads one by name or
            file).
        scenario: the simulated child (a `Scenario`, a name or a file).
        seed: the seed of every random choice (the same seed, the same story).
        hooks: functions to call on the session's events.
        recognizer: the shape recogniser; None: the shipped ``gesture`` model.
        log: the log file to write, if any.
        quiet: print no event lines.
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
