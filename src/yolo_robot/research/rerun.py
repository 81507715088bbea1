"""Re-run a simulated session from its log's header alone, and compare the events.

The header keeps everything a simulated session depends on: the character as played
(canonical TOML, checked against its SHA-256), the scenario's text and hash, the seed,
control rate, time limit, sync pattern and the shape model (found again by its hash: the
shipped default, the file the header names, or one given). The re-run uses the virtual
clock; a session recorded on the real clock can differ where ticks were late.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from yolo_robot.errors import YoloError
from yolo_robot.log import read_log
from yolo_robot.provenance import text_sha256

__all__ = ["RerunError", "RerunResult", "compare_records", "rerun_log", "session_from_header"]

#: Fields that differ between any two runs (when, not what).
VOLATILE = frozenset({"wall", "started_at"})
#: Header fields the Session itself writes (the rest came from the app as metadata).
_SESSION_FIELDS = frozenset(
    {
        "seq",
        "t",
        "wall",
        "type",
        "schema_version",
        "session_id",
        "started_at",
        "software",
        "character",
        "character_source",
        "character_toml",
        "character_sha256",
        "character_toml_error",
        "seed",
        "clock",
        "rate",
        "max_seconds",
        "body",
        "shapes_model",
        "sync_flashes",
        "versions",
        "recognition",
    }
)


class RerunError(YoloError, ValueError):
    """The log does not hold what a re-run needs (it says what is missing)."""


@dataclass
class RerunResult:
    """How the re-run compares with the log."""

    compared: int
    differences: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    records: list[dict[str, Any]] = field(default_factory=list)

    @property
    def same(self) -> bool:
        return not self.differences


def _strip(r: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in r.items() if k not in VOLATILE}


def compare_records(
    logged: Sequence[dict[str, Any]], rerun: Sequence[dict[str, Any]], limit: int = 5
) -> list[str]:
    """The first ``limit`` differences (by sequence) beyond the volatile fields."""
    out: list[str] = []
    for i, (a, b) in enumerate(zip(logged, rerun, strict=False)):
        a2, b2 = _strip(a), _strip(b)
        if a.get("type") == "session_start":
            a2.pop("versions", None), b2.pop("versions", None)
            a2.pop("software", None), b2.pop("software", None)
        if a2 != b2:
            keys = sorted(k for k in set(a2) | set(b2) if a2.get(k) != b2.get(k))
            was, now = [a2.get(k) for k in keys], [b2.get(k) for k in keys]
            out.append(
                f"event {i} ({a.get('type')} at t={a.get('t')}): differs in {', '.join(keys)}"
                f" (log {str(was)[:200]}, re-run {str(now)[:200]})"
            )
            if len(out) >= limit:
                return out
    if len(logged) != len(rerun):
        out.append(f"the log has {len(logged)} events, the re-run {len(rerun)}")
    return out


def _recognizer(spec: dict[str, Any] | None, given: Any, model: Path | None) -> Any:
    if given is not None:
        return given
    if spec is None:
        return None
    want = spec.get("sha256")
    cls = str(spec.get("class", ""))
    if not want:
        raise RerunError(
            f"the session used recogniser {cls or '?'} with no model hash; "
            "give the same recogniser (rerun_log(..., recognizer=...))"
        )
    from yolo_robot.shapes import load_recognizer
    from yolo_robot.shapes.model import SHIPPED_MODELS

    candidates: list[Path | str | None] = [model] if model is not None else []
    name = str(spec.get("name") or "")
    if not candidates:
        shipped = name in SHIPPED_MODELS or name.startswith("default:")
        candidates = [name] if shipped else [Path(name)] if name else []
    for c in candidates:
        if isinstance(c, Path) and not c.exists():
            continue
        r = load_recognizer(c)
        if r.model_sha256 == want:
            allowed = spec.get("allowed")
            if allowed:
                from yolo_robot.vocab import Shape

                r = r.restricted([Shape.parse(a) for a in allowed])
            return r
    raise RerunError(
        f"the shape model {name or '?'} (sha256 {want}) is not here "
        "(or its file changed): pass the same model with --shapes-model FILE"
    )


def session_from_header(
    header: dict[str, Any],
    *,
    recognizer: Any = None,
    shapes_model: Path | None = None,
) -> Any:
    """A Session that repeats the logged one (not run yet; its log is kept in memory)."""
    from yolo_robot.behaviors.sync import SyncFlash
    from yolo_robot.body.sim import SimBody, SimWorld
    from yolo_robot.characters.loader import load_characters_text
    from yolo_robot.clock import VirtualClock
    from yolo_robot.log import SessionLog
    from yolo_robot.scenario import scenario_from_text
    from yolo_robot.session import Session

    missing = [
        k
        for k in ("character_toml", "character_sha256", "scenario_toml", "seed", "rate")
        if header.get(k) is None
    ]
    if header.get("body") not in (None, "sim"):
        raise RerunError(
            f"the session ran on body {header.get('body')!r}: only simulated sessions "
            "(a scenario played the child) can be re-run"
        )
    if missing:
        raise RerunError(
            "the log's header lacks "
            + ", ".join(missing)
            + " (a log of an older version, or a session with no scenario): cannot re-run it"
        )
    text = str(header["character_toml"])
    if text_sha256(text) != header["character_sha256"]:
        raise RerunError("character_toml does not match character_sha256: the log was edited")
    scenario_text = str(header["scenario_toml"])
    if header.get("scenario_sha256") not in (None, text_sha256(scenario_text)):
        raise RerunError("scenario_toml does not match scenario_sha256: the log was edited")
    character = load_characters_text(text, str(header.get("character_source") or "<log>"))
    scenario = scenario_from_text(scenario_text, str(header.get("scenario_source") or "<log>"))
    seed = int(header["seed"])
    flashes = header.get("sync_flashes")
    metadata = {k: v for k, v in header.items() if k not in _SESSION_FIELDS}
    extra: dict[str, Any] = {}
    if "recognition" in header and "recognition" in getattr(Session, "__dataclass_fields__", {}):
        extra["recognition"] = header["recognition"]  # how shapes were recognised
    return Session(
        **extra,
        character=character,
        body=SimBody(SimWorld(scenario.child_actions(random.Random(seed)))),
        clock=VirtualClock(),
        recognizer=_recognizer(header.get("shapes_model"), recognizer, shapes_model),
        seed=seed,
        rate=float(header["rate"]),
        log=SessionLog(None),
        max_seconds=header.get("max_seconds"),
        metadata=metadata,
        session_id=str(header.get("session_id") or ""),
        sync=SyncFlash([(float(a), float(b)) for a, b in flashes]) if flashes else None,
    )


def rerun_log(
    path: Path,
    *,
    recognizer: Any = None,
    shapes_model: Path | None = None,
) -> RerunResult:
    """Re-run the session of ``path`` from its header; compare every event with the log."""
    logged = list(read_log(path))
    if not logged or logged[0].get("type") != "session_start":
        raise RerunError(f"{path}: no session_start header")
    header = logged[0]
    session = session_from_header(header, recognizer=recognizer, shapes_model=shapes_model)
    notes = []
    if header.get("clock") not in (None, "virtual"):
        notes.append(
            f"recorded on the {header.get('clock')} clock: late ticks can make events differ"
        )
    session.run()
    records = session.log.records
    from yolo_robot import __version__

    version = (header.get("versions") or {}).get("yolo_robot")
    if version != __version__:
        notes.append(f"recorded with yolo-robot {version}, re-run with {__version__}")
    diffs = compare_records(logged, records)
    return RerunResult(min(len(logged), len(records)), diffs, notes, records)
