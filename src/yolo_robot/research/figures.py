"""The figures researchers compute from a session, per session and by condition.

Kept apart from the report's drawing so that tests (and analysis scripts) can check the
numbers without matplotlib. A *response* is a social or creativity behaviour started
because of a touch (spec §5 rule 5); its latency runs from that touch's release.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from yolo_robot.research.model import RESPONSE_ROLES, SessionData

__all__ = ["PHASES", "ConditionFigures", "SessionFigures", "by_condition", "response_key"]

PHASES: tuple[str, ...] = ("rising_action", "climax", "falling_action")


def response_key(role: str, technique: str) -> str:
    """``social``, ``creativity/mirror`` or ``creativity/contrast``."""
    return f"{role}/{technique}" if technique else role


def _mean(xs: Sequence[float]) -> float | None:
    return round(statistics.fmean(xs), 3) if xs else None


def _median(xs: Sequence[float]) -> float | None:
    return round(statistics.median(xs), 3) if xs else None


@dataclass
class SessionFigures:
    """Counts and times of one session (seconds)."""

    participant: str
    session: str
    condition: str
    touches: int
    manipulation_seconds: float
    responses: dict[str, dict[str, int]]  # phase -> response key -> count
    latencies: list[float]
    attention_calls: int
    behaviours_by_role: dict[str, int] = field(default_factory=dict)

    @classmethod
    def of(cls, s: SessionData) -> SessionFigures:
        touches = s.tier("touch")
        responses: dict[str, dict[str, int]] = {}
        latencies: list[float] = []
        by_role: dict[str, int] = {}
        for iv in s.tier("behaviour"):
            by_role[iv.role] = by_role.get(iv.role, 0) + 1
            if iv.role in RESPONSE_ROLES:
                row = responses.setdefault(iv.phase or "none", {})
                key = response_key(iv.role, iv.technique)
                row[key] = row.get(key, 0) + 1
                if iv.detail.get("latency") is not None:
                    latencies.append(float(iv.detail["latency"]))
        return cls(
            participant=s.participant,
            session=s.session_id,
            condition=s.condition,
            touches=len(touches),
            manipulation_seconds=round(sum(iv.duration for iv in touches), 3),
            responses=responses,
            latencies=latencies,
            attention_calls=by_role.get("attention", 0),
            behaviours_by_role=by_role,
        )

    @property
    def responses_total(self) -> int:
        return sum(sum(row.values()) for row in self.responses.values())

    def as_dict(self) -> dict[str, Any]:
        return {
            "participant": self.participant,
            "session": self.session,
            "condition": self.condition,
            "touches": self.touches,
            "manipulation_seconds": self.manipulation_seconds,
            "responses": self.responses,
            "responses_total": self.responses_total,
            "latency_mean": _mean(self.latencies),
            "latency_median": _median(self.latencies),
            "latency_n": len(self.latencies),
            "attention_calls": self.attention_calls,
            "behaviours_by_role": self.behaviours_by_role,
        }


@dataclass
class ConditionFigures:
    """The same figures over the sessions of one condition (sums, and means per session)."""

    condition: str
    sessions: int
    touches: int
    manipulation_seconds: float
    responses: dict[str, dict[str, int]]
    latencies: list[float]
    attention_calls: int

    def as_dict(self) -> dict[str, Any]:
        n = max(self.sessions, 1)
        return {
            "condition": self.condition,
            "sessions": self.sessions,
            "touches": self.touches,
            "touches_per_session": round(self.touches / n, 3),
            "manipulation_seconds": round(self.manipulation_seconds, 3),
            "manipulation_seconds_per_session": round(self.manipulation_seconds / n, 3),
            "responses": self.responses,
            "responses_total": sum(sum(r.values()) for r in self.responses.values()),
            "latency_mean": _mean(self.latencies),
            "latency_median": _median(self.latencies),
            "latency_n": len(self.latencies),
            "attention_calls": self.attention_calls,
            "attention_calls_per_session": round(self.attention_calls / n, 3),
        }


def by_condition(figures: Sequence[SessionFigures]) -> list[ConditionFigures]:
    """Pool sessions by condition (sessions without one pool under "")."""
    out: dict[str, ConditionFigures] = {}
    for f in figures:
        c = out.setdefault(f.condition, ConditionFigures(f.condition, 0, 0, 0.0, {}, [], 0))
        c.sessions += 1
        c.touches += f.touches
        c.manipulation_seconds += f.manipulation_seconds
        c.latencies.extend(f.latencies)
        c.attention_calls += f.attention_calls
        for phase, row in f.responses.items():
            dst = c.responses.setdefault(phase, {})
            for k, v in row.items():
                dst[k] = dst.get(k, 0) + v
    return [out[k] for k in sorted(out)]
