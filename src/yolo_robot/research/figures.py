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

from yolo_robot.research.model import RESPONSE_KEYS, RESPONSE_ROLES, SessionData, Tier
from yolo_robot.vocab import Role

__all__ = [
    "MEASURES",
    "PHASES",
    "ConditionFigures",
    "ParticipantFigures",
    "SessionFigures",
    "Summary",
    "by_condition",
    "by_participant",
    "condition_summaries",
    "response_key",
    "responses_table",
    "t95",
]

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
    behaviors_by_role: dict[str, int] = field(default_factory=dict)

    @classmethod
    def of(cls, s: SessionData) -> SessionFigures:
        touches = s.tier(Tier.TOUCH)
        responses: dict[str, dict[str, int]] = {}
        latencies: list[float] = []
        by_role: dict[str, int] = {}
        for iv in s.tier(Tier.BEHAVIOR):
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
            attention_calls=by_role.get(Role.ATTENTION, 0),
            behaviors_by_role=by_role,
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
            # the file's key keeps its spelling: analysis scripts read it
            "behaviours_by_role": self.behaviors_by_role,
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


# -- participants, then conditions ----------------------------------------------------
#: The per-session measures aggregated per participant, then per condition.
MEASURES: tuple[str, ...] = (
    "touches",
    "manipulation_seconds",
    "responses_total",
    "latency_mean",
    "attention_calls",
)
#: Two-sided 95 % Student t quantiles by degrees of freedom (1-30); 1.96 beyond.
_T95 = (
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
)  # fmt: skip


def t95(df: int) -> float:
    """The t quantile for a two-sided 95 % interval with ``df`` degrees of freedom."""
    return _T95[df - 1] if 1 <= df <= len(_T95) else 1.96


def _measure(f: SessionFigures, name: str) -> float | None:
    if name == "latency_mean":
        return _mean(f.latencies)
    if name == "responses_total":
        return float(f.responses_total)
    return float(getattr(f, name))


@dataclass(frozen=True)
class Summary:
    """Mean, SD, n and a 95 % t interval of one measure over independent units."""

    n: int
    mean: float | None
    sd: float | None
    ci_low: float | None
    ci_high: float | None

    @classmethod
    def of(cls, xs: Sequence[float]) -> Summary:
        if not xs:
            return cls(0, None, None, None, None)
        m = statistics.fmean(xs)
        if len(xs) < 2:
            return cls(1, round(m, 3), None, None, None)
        sd = statistics.stdev(xs)
        half = t95(len(xs) - 1) * sd / len(xs) ** 0.5
        return cls(len(xs), round(m, 3), round(sd, 3), round(m - half, 3), round(m + half, 3))

    def as_dict(self) -> dict[str, Any]:
        return {
            "n": self.n,
            "mean": self.mean,
            "sd": self.sd,
            "ci95": None if self.ci_low is None else [self.ci_low, self.ci_high],
        }


@dataclass
class ParticipantFigures:
    """One participant in one condition: each measure averaged over their sessions."""

    participant: str
    condition: str
    sessions: int
    means: dict[str, float | None]

    def as_dict(self) -> dict[str, Any]:
        return {
            "participant": self.participant,
            "condition": self.condition,
            "sessions": self.sessions,
            **self.means,
        }


def by_participant(figures: Sequence[SessionFigures]) -> list[ParticipantFigures]:
    """Average each measure over a participant's sessions in each condition: the unit of
    analysis (sessions of one child are not independent)."""
    cells: dict[tuple[str, str], list[SessionFigures]] = {}
    for f in figures:
        cells.setdefault((f.condition, f.participant), []).append(f)
    out = []
    for (cond, pid), group in sorted(cells.items()):
        means: dict[str, float | None] = {}
        for name in MEASURES:
            values = [v for v in (_measure(f, name) for f in group) if v is not None]
            means[name] = _mean(values)
        out.append(ParticipantFigures(pid, cond, len(group), means))
    return out


def condition_summaries(
    participants: Sequence[ParticipantFigures],
) -> dict[str, dict[str, Summary]]:
    """condition → measure → summary over the participants' means (n = participants)."""
    out: dict[str, dict[str, Summary]] = {}
    for cond in sorted({p.condition for p in participants}):
        group = [p for p in participants if p.condition == cond]
        out[cond] = {
            name: Summary.of([v for v in (p.means[name] for p in group) if v is not None])
            for name in MEASURES
        }
    return out


def responses_table(
    figures: Sequence[SessionFigures],
) -> list[tuple[str, str, dict[str, int], int]]:
    """(condition, phase, response key → count, sessions) for every condition and phase."""
    keys = RESPONSE_KEYS
    rows = []
    for cond in sorted({f.condition for f in figures}):
        group = [f for f in figures if f.condition == cond]
        for phase in PHASES:
            counts = {k: sum(f.responses.get(phase, {}).get(k, 0) for f in group) for k in keys}
            rows.append((cond, phase, counts, len(group)))
    return rows
