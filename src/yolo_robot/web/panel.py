"""What every panel offers, typed: the live controller and a replay both are a `Panel`.

The page's app, its routes, the message handler and the hub's robot agent know a panel
only through these protocols, never a class: `PanelFeed` is what a watcher reads (the
typed `PanelState`, the events, whom to wake; `Published` is it, over a publisher),
`RobotPanel` adds the little the hub's robot agent asks, `Panel` all the page asks.
``page_config`` spells the page's configuration once for both kinds of panel.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from yolo_robot.body.sim import COUNTS_PER_METRE, ROBOT_DIAMETER
from yolo_robot.events import EndReason
from yolo_robot.web.hand import MAX_MOVE_COUNTS
from yolo_robot.web.runner import SPEEDS
from yolo_robot.web.snapshot import PanelState, seconds_or_none

if TYPE_CHECKING:
    from yolo_robot.behaviors import Behavior
    from yolo_robot.characters import Character
    from yolo_robot.research.study import StudyInfo

__all__ = ["MAX_UPLOAD_BYTES", "Panel", "PanelFeed", "RobotPanel", "StudyCodes", "page_config"]

#: Largest character upload accepted, in bytes of UTF-8 text.
MAX_UPLOAD_BYTES = 64 * 1024


@dataclass(frozen=True)
class StudyCodes:
    """The child's codes and consent as the page types them ("" for none): the fields of
    the page's ``study`` message. The panel checks them as the command line does."""

    participant: str
    condition: str
    consent_date: str = ""
    assent: str = ""
    age: str = ""


class PanelFeed(Protocol):
    """What a watcher of a panel reads: the typed states, the events, whom to wake."""

    @property
    def wakers(self) -> list[Callable[[], None]]:
        """Called when the touch, the behaviour or the status changes (return at once)."""

    @property
    def event_listeners(self) -> list[Callable[[dict[str, Any]], None]]:
        """Called with every log record as it is written (return at once, never raise)."""

    @property
    def event_seq(self) -> int: ...

    def state(self) -> PanelState: ...

    def snapshot(self) -> dict[str, Any]: ...

    def events_since(self, after: int, limit: int = 200) -> tuple[list[dict[str, Any]], int]: ...


class RobotPanel(PanelFeed, Protocol):
    """What the hub's robot agent uses: the feed, and what a hub's panel may ask."""

    @property
    def character(self) -> Character: ...

    @property
    def simulated(self) -> bool: ...

    def character_names(self) -> list[str]: ...

    def start(self) -> None: ...

    def stop(self, reason: str = EndReason.PANEL_STOP) -> None: ...

    def choose_character(self, name: str) -> None: ...


class Panel(RobotPanel, Protocol):
    """A panel the page steers (a replay refuses every change with a `PanelError`)."""

    @property
    def config_version(self) -> int: ...

    @property
    def running(self) -> bool: ...

    def config(self) -> dict[str, Any]: ...

    def trail_since(self, generation: int, index: int, limit: int = 4000) -> list[list[float]]: ...

    def shutdown(self) -> None: ...

    def wait_ended(self, timeout: float = 5.0) -> bool: ...

    def hold(self, holder: object = None) -> None: ...

    def release(self) -> None: ...

    def let_go(self, holder: object) -> None: ...

    def move(self, dx: float, dy: float) -> None: ...

    def set_speed(self, speed: float) -> None: ...

    def set_paused(self, paused: bool) -> None: ...

    def choose_character(self, name: str) -> None: ...

    def upload_character(self, text: str, filename: str = "upload.toml") -> Character: ...

    def set_study(self, codes: StudyCodes) -> None: ...

    def play(self, behavior_id: str) -> None: ...

    def try_behavior(self, behavior: Behavior) -> None: ...

    def characters_changed(self) -> None: ...

    def log_records(self) -> list[dict[str, Any]]: ...

    def log_jsonl(self) -> str: ...

    def sessions(self) -> list[dict[str, Any]]: ...

    def session_log(self, session_id: str) -> tuple[str, bytes]: ...


def page_config(
    character: Character,
    catalogue: Mapping[str, Behavior],
    characters: list[str],
    *,
    version: int,
    simulated: bool,
    adjustable_time: bool,
    recognizer: bool,
    study: StudyInfo | None,
) -> dict[str, Any]:
    """What the page needs to draw its controls; changes with ``version``."""
    return {
        "version": version,
        "character": character.name,
        "character_source": character.source,
        "characters": characters,
        "behaviours": [
            {"id": k, "name": b.name, "seconds": seconds_or_none(b.total_duration)}
            for k, b in catalogue.items()
        ],
        "simulated": simulated,
        "adjustable_time": adjustable_time,
        "speeds": list(SPEEDS),
        "robot_diameter": ROBOT_DIAMETER,
        "counts_per_metre": COUNTS_PER_METRE,
        "max_move_counts": MAX_MOVE_COUNTS,
        "max_upload_bytes": MAX_UPLOAD_BYTES,
        "story_seconds": character.creativity.total_seconds,
        "recognizer": recognizer,
        "study": None if study is None else study.header(),
    }
