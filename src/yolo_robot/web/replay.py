"""The panel replaying a recorded session: the same page, read-only, driven by a log.

``ReplayController`` is a ``PanelController`` whose "session" is a thread that walks a
``ReplayFeed`` in time (at ``speed`` × real time) and publishes what the page showed then:
phase, behaviour and why, lights, touch, shape and the event list. Everything that would
change the robot (touch, triggers, characters, speed) is refused: a replay is a record.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterable
from typing import Any

from yolo_robot import checks
from yolo_robot.characters import Character, find_character, list_characters
from yolo_robot.events import EndReason
from yolo_robot.research.replay import ReplayFeed
from yolo_robot.web.controller import PanelController, PanelError
from yolo_robot.web.snapshot import Snapshot, page_event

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


class ReplayController(PanelController):
    """Replays ``records`` for the page; ``start`` plays from the beginning again."""

    def __init__(
        self, records: Iterable[dict[str, Any]], *, speed: float = 1.0, rate: float = 50.0
    ) -> None:
        speed = checks.replay_speed(speed)  # the one range (an Invalid: a ValueError)
        self.feed = ReplayFeed(records)
        # simulated=False: no mat to drag, the page shows, it does not touch
        super().__init__(_character_of(self.feed.header), adjustable_time=False, simulated=False)
        self.replay_speed = float(speed)
        self.frame_period = 1.0 / rate
        self._replay_thread: threading.Thread | None = None
        self._stop_replay = threading.Event()
        self._shown = 0  # records already in the event list
        self._now = 0.0

    # -- the replay "session" ---------------------------------------------------------------
    def start(self) -> None:
        self.shutdown()
        with self._lock:
            self._generation += 1
            self._events.clear()
            self._shown = 0
            self._status = "running"
            self._end_reason = ""
            self._stop_replay = threading.Event()
        self.publish_at(0.0)
        thread = threading.Thread(target=self._play, name="yolo-replay", daemon=True)
        self._replay_thread = thread
        thread.start()

    def _play(self) -> None:
        stop = self._stop_replay
        began = time.monotonic()
        while not stop.is_set():
            t = (time.monotonic() - began) * self.replay_speed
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
            for r in self.feed.events_until(t, self._shown):
                self._event_seq += 1
                self._events.append((self._event_seq, page_event(r)))
                self._shown += 1
            view = self.feed.state_at(t)
            behavior = view["behavior"]
            shown = Snapshot(
                held=view["held"],
                touched=view["held"],
                phase=view["phase"],
                story_time=view["story_time"],
                time_left=self.character.creativity.total_seconds - view["story_time"],
                behavior=behavior,
                shape=view["shape"],
            ).to_json()
            self._snap_seq += 1
            self._snapshot = {
                "seq": self._snap_seq,
                **self._status_fields(),
                "character": str(self.feed.header.get("character") or self.character.name),
                "speed": self.replay_speed,
                **shown,
                "replay": True,
                **{k: v for k, v in view.items() if k != "ended"},
            }
            key = (view["held"], behavior["id"] if behavior else 0, self._status)
        if key != self._wake_key:
            self._wake_key = key
            self._wake()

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
    def config(self) -> dict[str, Any]:
        cfg = super().config()
        cfg.update(
            behaviours=[],  # nothing to trigger
            characters=[],
            simulated=False,
            adjustable_time=False,
            replay={
                "session_id": self.feed.header.get("session_id"),
                "seconds": self.feed.end_time,
                "speed": self.replay_speed,
            },
        )
        cfg["character"] = str(self.feed.header.get("character") or self.character.name)
        return cfg

    def log_records(self) -> list[dict[str, Any]]:
        return self.feed.events_until(self._now)

    def trail_since(self, generation: int, index: int, limit: int = 4000) -> list[list[float]]:
        return []

    # -- read-only --------------------------------------------------------------------------
    def hold(self) -> None:
        raise PanelError(_READ_ONLY)

    def release(self) -> None:
        raise PanelError(_READ_ONLY)

    def move(self, dx: float, dy: float) -> None:
        raise PanelError(_READ_ONLY)

    def play(self, behavior_id: str) -> None:
        raise PanelError(_READ_ONLY)

    def choose_character(self, name: str) -> None:
        raise PanelError(_READ_ONLY)

    def upload_character(self, text: str, filename: str = "upload.toml") -> Character:
        raise PanelError(_READ_ONLY)

    def set_speed(self, speed: float) -> None:
        raise PanelError(_READ_ONLY)

    def set_paused(self, paused: bool) -> None:
        raise PanelError(_READ_ONLY)

    def set_study(
        self,
        participant: str,
        condition: str,
        consent_date: str = "",
        assent: str = "",
        age: str = "",
    ) -> None:
        raise PanelError(_READ_ONLY)
