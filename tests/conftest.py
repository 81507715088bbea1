"""Shared helpers: run a whole session in virtual time from TOML text."""

from __future__ import annotations

import random
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.characters import Character, find_character, load_character_text
from yolo_robot.clock import VirtualClock
from yolo_robot.log import SessionLog
from yolo_robot.scenario import Scenario, parse_scenario
from yolo_robot.session import Session, SessionResult
from yolo_robot.shapes.base import Recognizer

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """Debian's chromium for the browser tests of one module, the panel's and the hub's.

    One fixture, so that no test opens a second ``sync_playwright()`` while another lives
    (Playwright refuses it); closed with its module, because while it lives the main
    thread has a running event loop and a later test's ``asyncio.run`` fails."""
    from yolo_robot.testing import CHROMIUM, CHROMIUM_ARGS

    if not CHROMIUM.exists():
        pytest.skip("Debian's chromium is not installed (apt-get install -y chromium)")
    sync_api = pytest.importorskip("playwright.sync_api", reason="pip install 'yolo-robot[dev]'")
    with sync_api.sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture(scope="session", autouse=True)
def _session_logs_in_a_temporary_folder(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """``yolo-robot sim`` keeps every session's log (in a checkout: its logs/); the test
    run's own ``sim`` processes keep theirs in a temporary folder instead."""
    import os

    from yolo_robot.session import LOG_DIR_ENV

    before = os.environ.get(LOG_DIR_ENV)
    os.environ[LOG_DIR_ENV] = str(tmp_path_factory.mktemp("sim-logs"))
    yield
    if before is None:
        os.environ.pop(LOG_DIR_ENV, None)
    else:
        os.environ[LOG_DIR_ENV] = before


@pytest.fixture
def behavior_registries() -> Iterator[None]:
    """Puts the light-kind and movement registries back as they were after the test, so a
    kind a test (or an example it runs) registers never leaks into the next one."""
    from yolo_robot.behaviors import LIGHT_KINDS, MOVEMENTS

    saved = [(registry, dict(registry)) for registry in (LIGHT_KINDS, MOVEMENTS)]
    try:
        yield
    finally:
        for registry, before in saved:
            registry.clear()
            registry.update(before)


def shared_dir() -> Path:
    import os

    return Path(os.environ.get("YOLO_SHARED_DIR", REPO.parent / "shared"))


_PER_RUN = frozenset({"seq", "wall", "session_id", "started_at"})


@dataclass
class Played:
    session: Session
    result: SessionResult
    world: SimWorld

    @property
    def events(self) -> list[dict[str, Any]]:
        """The logged events without what differs between identical runs or only numbers
        them (schema 2's ``seq``, ``wall``, ``session_id``, ``started_at``; tested in
        tests/research); ``records`` has them all."""
        return [{k: v for k, v in r.items() if k not in _PER_RUN} for r in self.session.log.records]

    @property
    def records(self) -> list[dict[str, Any]]:
        return self.session.log.records

    def of(self, type_: str, **match: Any) -> list[dict[str, Any]]:
        return [
            e
            for e in self.events
            if e["type"] == type_ and all(e.get(k) == v for k, v in match.items())
        ]

    def starts(self, role: str | None = None) -> list[dict[str, Any]]:
        return self.of("behavior_start", **({"role": role} if role else {}))


def play(
    character: Character | str,
    scenario: Scenario | str,
    *,
    seed: int = 1,
    recognizer: Recognizer | None = None,
    max_seconds: float | None = None,
    log_path: Path | None = None,
) -> Played:
    ch = find_character(character) if isinstance(character, str) else character
    sc = (
        parse_scenario(tomllib.loads(scenario), "test.toml")
        if isinstance(scenario, str)
        else scenario
    )
    world = SimWorld(sc.child_actions(random.Random(seed)))
    session = Session(
        clock=VirtualClock(),
        character=ch,
        body=SimBody(world),
        recognizer=recognizer,
        seed=seed,
        log=SessionLog(log_path),
        max_seconds=max_seconds if max_seconds is not None else sc.last_time + 3600,
    )
    result = session.run()
    return Played(session, result, world)


def character(text: str) -> Character:
    return load_character_text(text, "test.toml")


def touches(*spans: tuple[float, float], shape: str | None = None) -> str:
    """Scenario TOML: a hold/release per (start, end); with a drag of ``shape`` if given."""
    out = []
    for a, b in spans:
        out.append(f'[[actions]]\nat = {a}\ndo = "hold"\n')
        if shape:
            secs = max(0.1, (b - a) - 0.2)
            out.append(
                f'[[actions]]\nat = {a + 0.1}\ndo = "drag"\nshape = "{shape}"\nseconds = {secs}\n'
            )
        out.append(f'[[actions]]\nat = {b}\ndo = "release"\n')
    return "\n".join(out)


@pytest.fixture
def tmp_log(tmp_path: Path) -> Path:
    return tmp_path / "session.jsonl"
