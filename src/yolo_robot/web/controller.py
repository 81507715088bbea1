"""The panel's controller: a thin facade over the parts that run and show the sessions.

The web layer never touches the engine directly: it calls a `Panel` (web/panel.py), and
this is the live one. Its parts each do one thing:

- `SessionRunner` (web/runner.py) starts, stops and restarts sessions, each built by
  ``build_session`` from one `SessionSpec` and run on a `SessionThread`, with a clock from
  `PanelTime` (a clock factory; tests give a `ManualTime` and step it instead of sleeping);
- `SimulatedHand` (web/hand.py) is the page's hand on the simulated mat: hold, move, let go;
- `PanelSetup` (web/setup.py) checks a character or study codes whole, then starts with them;
- `SnapshotPublisher` (web/publisher.py) holds the latest typed `PanelState` (published by
  one reference assignment, so the loop never waits for the page), the page's events and
  the wakers;
- `SessionArchive` (web/archive.py) lists and serves the logs of this run's sessions.

The same controller wraps any ``Body``: the simulator (where the page is the child's hand)
or a real robot (where the page watches, triggers behaviours and can always STOP it).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yolo_robot import DEFAULT_CHARACTER
from yolo_robot.behaviors import Behavior
from yolo_robot.body.base import Body
from yolo_robot.characters import Character, find_character, list_characters
from yolo_robot.characters.model import behavior_catalogue
from yolo_robot.clock import ManualTime
from yolo_robot.errors import PanelError
from yolo_robot.events import EndReason
from yolo_robot.launch import SessionSpec
from yolo_robot.session import DEFAULT_RATE
from yolo_robot.shapes.base import Recognizer
from yolo_robot.web.archive import SessionArchive, jsonl
from yolo_robot.web.hand import MAX_MOVE_COUNTS, SimulatedHand
from yolo_robot.web.panel import MAX_UPLOAD_BYTES, StudyCodes, page_config
from yolo_robot.web.publisher import Published, SnapshotPublisher
from yolo_robot.web.runner import SPEEDS, ClockFactory, LiveSession, PanelTime, SessionRunner
from yolo_robot.web.setup import PanelSetup
from yolo_robot.web.snapshot import trail_points

if TYPE_CHECKING:
    from yolo_robot.research.study import StudyInfo

__all__ = [
    "MAX_MOVE_COUNTS",
    "MAX_UPLOAD_BYTES",
    "SPEEDS",
    "ClockFactory",
    "PanelController",
    "PanelError",
    "behavior_catalogue",
]


class PanelController(Published):
    """Starts, stops and steers sessions of one character on one kind of body."""

    def __init__(
        self,
        character: Character | str = DEFAULT_CHARACTER,
        *,
        make_body: Callable[[], Body] | None = None,
        recognizer: Recognizer | None = None,
        rate: float = DEFAULT_RATE,
        seed: int | None = None,
        adjustable_time: bool | None = None,
        log_dir: str | Path | None = None,
        study: StudyInfo | None = None,
        fsync: bool | None = None,
        spec: SessionSpec | None = None,
        wall: ManualTime | None = None,
        session_nice: int | None = None,
        clock_factory: ClockFactory | None = None,
        simulated: bool | None = None,
    ) -> None:
        """``spec``, when given, is what every session is made of (its character, seed,
        rate, recogniser, log folder, study metadata), instead of the other arguments;
        the body comes from ``make_body`` (None: the simulator `build_session` makes,
        its child played from the spec's scenario with the session's seed, so the
        session re-runs from its log) and the clock from ``clock_factory(speed, paused)``
        (None: an `AdjustableClock` where time may be adjusted, else the real clock).
        ``simulated`` (default: no ``make_body``) says whether the page shows the mat.
        ``wall`` (tests) is the wall time of the adjustable clock: a `ManualTime`
        the test steps, so a panel test runs in exact session time, without sleeping.
        ``session_nice``: each session's thread runs at that nice value (a simulated robot
        sharing a laptop, see ``SessionThread``)."""
        if spec is None:
            spec = SessionSpec(
                find_character(character) if isinstance(character, str) else character,
                recognizer=recognizer,
                rate=rate,
                seed=seed,
                log_dir=log_dir,
                study=study,
                fsync=fsync,
            )
        self.wall = wall
        self.simulated = make_body is None if simulated is None else simulated
        self.adjustable_time = self.simulated if adjustable_time is None else adjustable_time
        self.recognizer = spec.recognizer
        self.publisher = SnapshotPublisher()
        self.archive = SessionArchive()
        self.runner = SessionRunner(
            replace(spec, metadata={"app": "web-panel", **spec.metadata}, max_seconds=None),
            self.publisher,
            PanelTime(self.adjustable_time, clock_factory, wall),
            self.archive,
            make_body=make_body,
            simulated=self.simulated,
            session_nice=session_nice,
        )
        self.setup = PanelSetup(self.runner, behavior_catalogue)

    # -- what the parts know ----------------------------------------------------------------
    @property
    def spec(self) -> SessionSpec:
        """What the next session is made of (its character and study codes too)."""
        return self.runner.spec

    @property
    def character(self) -> Character:
        return self.runner.spec.character

    @property
    def study(self) -> StudyInfo | None:
        """The study metadata of the next sessions (header, sync, log name)."""
        return self.runner.spec.study

    @property
    def rate(self) -> float:
        """The control rate of the sessions (Hz)."""
        return self.runner.spec.rate

    @property
    def live(self) -> LiveSession | None:
        """The session of the latest start and its clock, world and hand (tests step it)."""
        return self.runner.live

    @property
    def config_version(self) -> int:
        return self.runner.config_version

    @property
    def running(self) -> bool:
        return self.runner.running

    # -- sessions ---------------------------------------------------------------------------
    def start(self) -> None:
        """Start a new session (stopping the one that runs); a STOP meanwhile wins."""
        self.runner.start()

    def stop(self, reason: str = EndReason.PANEL_STOP) -> None:
        """End the session now (never waits; voids every start in progress)."""
        self.runner.stop(reason)

    def shutdown(self) -> None:
        self.runner.shutdown()

    def wait_ended(self, timeout: float = 5.0) -> bool:
        return self.runner.wait_ended(timeout)

    # -- characters and study codes (they start a new session) -----------------------------
    def character_names(self) -> list[str]:
        return list_characters()

    def choose_character(self, name: str) -> None:
        """Switch to a shipped character by name (never a path) and start afresh."""
        self.setup.choose_character(name)

    def upload_character(self, text: str, filename: str = "upload.toml") -> Character:
        """Validate an uploaded character; apply it only when it has no problem at all."""
        return self.setup.upload_character(text, filename)

    def set_study(self, codes: StudyCodes) -> None:
        """Set the child's codes and consent ("" for none) for the next sessions."""
        self.setup.set_study(codes)

    def characters_changed(self) -> None:
        """The characters folder changed (the designer saved): pages redraw their list."""
        self.runner.bump_config()

    # -- the child's hand (simulated body), time, Wizard of Oz ------------------------------
    def _hand(self) -> SimulatedHand:
        live = self.runner.live
        if live is None:
            raise PanelError("no session is running: press Start")
        return live.hand

    def hold(self, holder: object = None) -> None:
        """Hold the robot (``holder``: the page's connection, which ``let_go`` names)."""
        self._hand().hold(holder)

    def release(self) -> None:
        self._hand().release()

    def let_go(self, holder: object) -> None:
        """A page went away: release the robot if that page holds it."""
        live = self.runner.live
        if live is not None:
            live.hand.let_go(holder)

    def move(self, dx: float, dy: float) -> None:
        """Move the held robot by a hand movement in optical-sensor counts."""
        self._hand().move(dx, dy)

    def set_speed(self, speed: float) -> None:
        self.runner.set_speed(speed)

    def set_paused(self, paused: bool) -> None:
        self.runner.set_paused(paused)

    def play(self, behavior_id: str) -> None:
        """Play one of the character's behaviours now, interrupting what runs."""
        behavior = self.setup.catalogue.get(behavior_id)
        if behavior is None:
            raise PanelError(f"the character has no behaviour {behavior_id!r}")
        self._play_now(behavior)

    def try_behavior(self, behavior: Behavior) -> None:
        """Play a behaviour the designer built (checked by the loader) now, starting a
        session first if none runs: the designer's "Try it"."""
        if not self.running:
            self.start()
        self._play_now(behavior)

    def _play_now(self, behavior: Behavior) -> None:
        live = self.runner.live
        if live is None or not live.thread.alive:
            raise PanelError("no session is running: press Start")
        session = live.session
        session.call_soon(lambda: session.planner.play(session.now, behavior))

    # -- what the page sees -----------------------------------------------------------------
    def config(self) -> dict[str, Any]:
        """What the page needs to draw its controls; changes with ``config_version``."""
        return page_config(
            self.character,
            self.setup.catalogue,
            list_characters(),
            version=self.config_version,
            simulated=self.simulated,
            adjustable_time=self.adjustable_time,
            recognizer=self.recognizer is not None,
            study=self.study,
        )

    def trail_since(self, generation: int, index: int, limit: int = 4000) -> list[list[float]]:
        """Points of the simulated robot's path from ``index`` on, if still current."""
        live = self.runner.live
        if live is None or live.world is None or live.generation != generation:
            return []
        return trail_points(live.world, index, limit)

    def log_records(self) -> list[dict[str, Any]]:
        live = self.runner.live
        return list(live.session.log.records) if live is not None else []

    def log_jsonl(self) -> str:
        return jsonl(self.log_records())

    def sessions(self) -> list[dict[str, Any]]:
        """The sessions of this run, oldest first: what ``GET /api/sessions`` lists."""
        return self.archive.sessions()

    def session_log(self, session_id: str) -> tuple[str, bytes]:
        """(character name, whole JSONL log) of one session of this run; else `PanelError`."""
        return self.archive.session_log(session_id)
