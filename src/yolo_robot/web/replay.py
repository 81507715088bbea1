"""The panel replaying a recorded session: the same page, read-only, driven by a log.

``ReplayController`` is a `Panel` whose "session" is a thread that walks a
``ReplayFeed`` in time (at ``speed`` × real time) and publishes, through the same
`SnapshotPublisher` as a live panel, what the page showed then:
phase, behaviour and why, lights, touch, shape and the event list. Everything that would
change the robot (touch, triggers, characters, speed) is refused: a replay is a record.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable
from typing import Any

from yolo_robot import checks
from yolo_robot.behaviors import Behavior
from yolo_robot.characters import Character, find_character, list_characters
from yolo_robot.errors import PanelError
from yolo_robot.events import EndReason
from yolo_robot.research.replay import ReplayFeed
from yolo_robot.web.archive import jsonl
from yolo_robot.web.panel import StudyCodes, page_config
from yolo_robot.web.publisher import Published, SnapshotPublisher
from yolo_robot.web.snapshot import PanelStatus, Snapshot

__all__ = ["ReplayController"]

_READ_ONLY = "this is a replay of a recorded session: it cannot be changed"


def _character_of(header: dict[str, Any]) -> Character:
    """The shipped character the log names, for the story length; Neutral if unknown."""
    source = str(header.get("character_source") or "")
    name = source.removesuffix(".toml")
    if name in list_characters():
        return find_character(name)
    wanted = str(header.get("character") or "").lower()
    return find_character(wanted if wanted in list_characters() else "neutral")


class ReplayController(Published):
    """Replays ``records`` for the page, a read-only `Panel`; ``start`` plays from the
    beginning again. ``monotonic`` is the machine's clock the replay walks on."""

    def __init__(
        self,
        records: Iterable[dict[str, Any]],
        *,
        speed: float = 1.0,
        rate: float = 50.0,
        monotonic: Callable[[], float] = time.monotonic,
    ) -> None:
        speed = checks.replay_speed(speed)  # the one range (an Invalid: a ValueError)
        self.feed = ReplayFeed(records)
        self.character = _character_of(self.feed.header)
        #: No mat to drag: the page shows, it does not touch.
        self.simulated = False
        self.replay_speed = float(speed)
        self.frame_period = 1.0 / rate
        self.monotonic = monotonic
        self.publisher = SnapshotPublisher()
        self._lock = threading.Lock()
        self._replay_thread: threading.Thread | None = None
        self._stop_replay = threading.Event()
        self._shown = 0  # records already in the event list
        self._now = 0.0
        self._generation = 0
        self._status = "stopped"
        self._end_reason = ""
        self.publish_at(0.0)

    @property
    def config_version(self) -> int:
        return 1

    # -- the replay "session" ---------------------------------------------------------------
    def start(self) -> None:
        self.shutdown()
        with self._lock:
            self._generation += 1
            self.publisher.new_session()
            self._shown = 0
            self._status, self._end_reason = "running", ""
            self._stop_replay = threading.Event()
        self.publish_at(0.0)
        thread = threading.Thread(target=self._play, name="yolo-replay", daemon=True)
        self._replay_thread = thread
        thread.start()

    def _play(self) -> None:
        stop = self._stop_replay
        began = self.monotonic()
        while not stop.is_set():
            t = (self.monotonic() - began) * self.replay_speed
            if t >= self.feed.end_time:
                self.publish_at(self.feed.end_time)
                break
            self.publish_at(t)
            stop.wait(self.frame_period)
        with self._lock:
            if self._status == "running":
                self._status = "ended"
                self._end_reason = (
                    EndReason.REPLAY_END if not stop.is_set() else EndReason.REPLAY_STOPPED
                )
        self.publish_at(self._now)

    def publish_at(self, t: float) -> None:
        """Publish the state at session time ``t`` and the events up to it (tests call it)."""
        with self._lock:
            self._now = t
            shown = self.feed.events_until(t, self._shown)
            self.publisher.show(*shown)
            self._shown += len(shown)
            view = self.feed.state_at(t)
            status = PanelStatus(
                status=self._status,
                end_reason=self._end_reason,
                speed=self.replay_speed,
                character=str(self.feed.header.get("character") or self.character.name),
                generation=self._generation,
            )
            snapshot = Snapshot(
                held=view["held"],
                touched=view["held"],
                phase=view["phase"],
                story_time=view["story_time"],
                time_left=self.character.creativity.total_seconds - view["story_time"],
                behavior=view["behavior"],
                shape=view["shape"],
                # the feed's own spelling of what it knows (its light, as it was logged)
                extra={"replay": True, **{k: v for k, v in view.items() if k != "ended"}},
            )
            self.publisher.publish(status, snapshot)

    def stop(self, reason: str = EndReason.PANEL_STOP) -> None:
        self._stop_replay.set()

    def shutdown(self) -> None:
        self._stop_replay.set()
        thread = self._replay_thread
        if thread is not None and thread.is_alive():
            thread.join(timeout=5.0)

    @property
    def running(self) -> bool:
        thread = self._replay_thread
        return thread is not None and thread.is_alive()

    def wait_ended(self, timeout: float = 5.0) -> bool:
        thread = self._replay_thread
        if thread is not None:
            thread.join(timeout)
        return not self.running

    # -- what the page sees -----------------------------------------------------------------
    def character_names(self) -> list[str]:
        return []

    def config(self) -> dict[str, Any]:
        cfg = page_config(
            self.character,
            {},  # nothing to trigger
            [],
            version=self.config_version,
            simulated=False,
            adjustable_time=False,
            recognizer=False,
            study=None,
        )
        cfg["character"] = str(self.feed.header.get("character") or self.character.name)
        cfg["replay"] = {
            "session_id": self.feed.header.get("session_id"),
            "seconds": self.feed.end_time,
            "speed": self.replay_speed,
        }
        return cfg

    def log_records(self) -> list[dict[str, Any]]:
        return self.feed.events_until(self._now)

    def log_jsonl(self) -> str:
        return jsonl(self.log_records())

    def trail_since(self, generation: int, index: int, limit: int = 4000) -> list[list[float]]:
        return []

    def sessions(self) -> list[dict[str, Any]]:
        return []

    def session_log(self, session_id: str) -> tuple[str, bytes]:
        raise PanelError("no such session in this run")

    # -- read-only --------------------------------------------------------------------------
    def hold(self, holder: object = None) -> None:
        raise PanelError(_READ_ONLY)

    def release(self) -> None:
        raise PanelError(_READ_ONLY)

    def let_go(self, holder: object) -> None:
        """Nothing to let go: a replay is never held."""

    def move(self, dx: float, dy: float) -> None:
        raise PanelError(_READ_ONLY)

    def play(self, behavior_id: str) -> None:
        raise PanelError(_READ_ONLY)

    def try_behavior(self, behavior: Behavior) -> None:
        raise PanelError(_READ_ONLY)

    def characters_changed(self) -> None:
        """Nothing to redraw: a replay offers no characters."""

    def choose_character(self, name: str) -> None:
        raise PanelError(_READ_ONLY)

    def upload_character(self, text: str, filename: str = "upload.toml") -> Character:
        raise PanelError(_READ_ONLY)

    def set_speed(self, speed: float) -> None:
        raise PanelError(_READ_ONLY)

    def set_paused(self, paused: bool) -> None:
        raise PanelError(_READ_ONLY)

    def set_study(self, codes: StudyCodes) -> None:
        raise PanelError(_READ_ONLY)
