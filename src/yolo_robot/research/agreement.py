"""Agreement between two coders (ELAN tiers or BORIS tabular exports), and with the log.

Each coder's annotations are read as (tier, start, end, code); the time both coded is cut
into slices (0.5 s by default) and each slice gets, per tier, the code that covers its
midpoint (``none`` when nothing does). Cohen's kappa (scikit-learn's
``cohen_kappa_score``) and the percent of slices that agree are computed per tier, and per
code as presence/absence of that code. Against the robot's own log the same is done for
the tiers whose codes are its events (``child touch``, ``shape``, ``phase``, ``robot
behaviour``, ``sync``, ``robot faults``), the log mapped to video time by ``VideoSync``.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from yolo_robot.errors import ExportError
from yolo_robot.research.model import SessionData, VideoSync

__all__ = [
    "NONE",
    "Agreement",
    "Annotation",
    "TierAgreement",
    "agreement",
    "in_session_time",
    "log_annotations",
    "read_annotations",
    "read_sync",
    "slices",
]

#: The code of a slice nothing covers.
NONE = "none"
DEFAULT_SLICE = 0.5


@dataclass(frozen=True)
class Annotation:
    tier: str
    start: float
    end: float
    code: str


@dataclass
class TierAgreement:
    """One tier: kappa and percent agreement over its slices, and per code."""

    tier: str
    slices: int
    kappa: float | None  # None: undefined (both coders gave every slice one code)
    percent: float
    #: code -> (kappa of its presence/absence, percent agreement, slices A, slices B)
    codes: dict[str, tuple[float | None, float, int, int]] = field(default_factory=dict)


@dataclass
class Agreement:
    a: str
    b: str
    slice_seconds: float
    tiers: list[TierAgreement]
    #: tier -> the one coder who coded it (not compared: said, never dropped silently)
    one_coder: dict[str, str] = field(default_factory=dict)


def _read_eaf(path: Path) -> list[Annotation]:
    from pympi.Elan import Eaf

    try:
        eaf = Eaf(str(path))
    except Exception as exc:  # noqa: BLE001 - pympi raises anything on a bad file
        raise ExportError(f"{path}: not an ELAN file ({type(exc).__name__}: {exc})") from None
    out = []
    for tier in eaf.get_tier_names():
        try:
            data = eaf.get_annotation_data_for_tier(tier)
        except (KeyError, ValueError):
            continue  # a symbolic tier (its annotations refer to a parent's)
        for row in data:
            start, end, value = row[0], row[1], row[2]
            if str(value).strip():
                out.append(Annotation(tier, start / 1000, end / 1000, str(value).strip()))
    return out


def _column(names: Sequence[str], *want: str) -> str | None:
    lower = {n.strip().lower(): n for n in names}
    return next((lower[w] for w in want if w in lower), None)


def _read_boris(path: Path) -> list[Annotation]:
    """A BORIS tabular export (TSV or CSV): events (``Time``, ``Behavior type``
    START/STOP/POINT) or aggregated (``Start (s)``, ``Stop (s)``). The tier is the
    subject, the code the behaviour (with its modifiers)."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise ExportError(f"{path}: cannot read it as UTF-8 text ({exc})") from None
    if not text.strip():
        raise ExportError(f"{path}: empty, not a BORIS tabular export")
    dialect = "excel-tab" if "\t" in text.splitlines()[0] else "excel"
    rows = list(csv.DictReader(text.splitlines(), dialect=dialect))
    names = list(rows[0]) if rows else []
    behavior = _column(names, "behavior", "behaviour", "code")
    subject = _column(names, "subject")
    modifiers = _column(names, "modifiers", "modifier")
    start, stop = _column(names, "start (s)"), _column(names, "stop (s)")
    time, kind = _column(names, "time"), _column(names, "behavior type", "status")
    if behavior is None or not ((start and stop) or (time and kind)):
        raise ExportError(
            f"{path}: not a BORIS tabular export (needs Behavior and Time with Behavior "
            f"type, or Start (s) and Stop (s); found {', '.join(names) or 'no columns'})"
        )
    out: list[Annotation] = []
    opened: dict[tuple[str, str], float] = {}
    for n, row in enumerate(rows, start=2):
        tier = (row.get(subject) or "").strip() if subject else ""
        code = (row.get(behavior) or "").strip()
        mods = (row.get(modifiers) or "").strip() if modifiers else ""
        if mods and mods.lower() not in ("none", "nan"):
            code = f"{code} ({mods})"
        tier = tier or "behaviours"
        try:
            if start and stop:
                out.append(Annotation(tier, float(row[start]), float(row[stop]), code))
                continue
            assert time is not None and kind is not None
            t, status = float(row[time]), (row.get(kind) or "").strip().upper()
        except (TypeError, ValueError):
            raise ExportError(f"{path}: line {n}: a time that is not a number") from None
        key = (tier, code)
        if status == "POINT":
            out.append(Annotation(tier, t, t, code))
        elif status == "START":
            opened[key] = t
        elif status == "STOP" and key in opened:
            out.append(Annotation(tier, opened.pop(key), t, code))
        else:
            raise ExportError(f"{path}: line {n}: {status or 'no'} event of {code!r} unpaired")
    return out


def read_annotations(path: Path) -> list[Annotation]:
    """A coder's annotations: an ELAN file (.eaf) or a BORIS tabular export (.tsv/.csv)."""
    if not path.is_file():
        raise ExportError(f"{path}: no such file")
    if path.suffix.lower() == ".eaf":
        return _read_eaf(path)
    if path.suffix.lower() in (".tsv", ".csv", ".txt"):
        return _read_boris(path)
    raise ExportError(f"{path}: give an ELAN file (.eaf) or a BORIS tabular export (.tsv, .csv)")


def read_sync(path: Path) -> VideoSync | None:
    """The video mapping an ELAN export recorded (``yolo:video_offset_s``,
    ``yolo:video_scale``: ``--offset`` or ``--sync-marks``); None for a file without one
    (a BORIS export, an ELAN file made by hand)."""
    if path.suffix.lower() != ".eaf":
        return None
    from pympi.Elan import Eaf

    props = dict(Eaf(str(path)).properties)
    offset, scale = props.get("yolo:video_offset_s"), props.get("yolo:video_scale")
    if offset is None and scale is None:
        return None
    try:
        sync = VideoSync(float(offset or 0.0), float(scale or 1.0))
    except ValueError:
        raise ExportError(
            f"{path}: yolo:video_offset_s {offset!r} / yolo:video_scale {scale!r} are not numbers"
        ) from None
    if not (math.isfinite(sync.offset) and math.isfinite(sync.scale) and sync.scale > 0):
        raise ExportError(f"{path}: yolo:video_scale {scale!r} must be a number > 0")
    return sync


def in_session_time(annotations: Sequence[Annotation], sync: VideoSync) -> list[Annotation]:
    """Video-time annotations back in session time (``t = (video - offset) / scale``)."""

    def back(v: float) -> float:
        return (v - sync.offset) / sync.scale

    return [Annotation(a.tier, back(a.start), back(a.end), a.code) for a in annotations]


def log_annotations(session: SessionData, sync: VideoSync | None = None) -> list[Annotation]:
    """The robot's own log as a coder's annotations, under the ELAN export's tier names."""
    from yolo_robot.research.elan import EAF_TIERS

    sync = sync or VideoSync()
    tiers = {model: eaf for eaf, model in EAF_TIERS.items()}
    return [
        Annotation(tiers[iv.tier], sync(iv.onset), sync(iv.end), iv.value)
        for iv in session.intervals
        if iv.tier in tiers
    ]


def slices(annotations: Sequence[Annotation], tier: str, n: int, width: float) -> list[str]:
    """The code of each slice of ``tier`` (at its midpoint; instants in the slice they are
    in; ``none`` where nothing is; several codes at once joined with ``+``)."""
    out = [set[str]() for _ in range(n)]
    for a in annotations:
        if a.tier != tier:
            continue
        if a.end <= a.start:  # an instant
            i = int(a.start // width)
            if 0 <= i < n:
                out[i].add(a.code)
            continue
        first = max(0, math.ceil(a.start / width - 0.5))
        for i in range(first, n):
            mid = (i + 0.5) * width
            if mid >= a.end:
                break
            if mid >= a.start:
                out[i].add(a.code)
    return ["+".join(sorted(s)) if s else NONE for s in out]


def _kappa(a: Sequence[str], b: Sequence[str]) -> float | None:
    from sklearn.metrics import cohen_kappa_score

    if len(set(a) | set(b)) < 2:
        return None  # one code everywhere: chance agreement is 1, kappa undefined
    return float(cohen_kappa_score(a, b))


def agreement(
    a: Sequence[Annotation],
    b: Sequence[Annotation],
    *,
    names: tuple[str, str] = ("A", "B"),
    slice_seconds: float = DEFAULT_SLICE,
    tiers: Sequence[str] | None = None,
) -> Agreement:
    """Kappa and percent agreement per tier both coders coded (or ``tiers``)."""
    if not slice_seconds > 0:
        raise ExportError("the time slice must be > 0 s")
    both = sorted({x.tier for x in a} & {x.tier for x in b})
    chosen = list(tiers) if tiers else both
    missing = [t for t in chosen if t not in both]
    if missing or not chosen:
        raise ExportError(
            f"no tier coded by both {names[0]} and {names[1]}"
            if not chosen
            else f"tier(s) {', '.join(missing)} not coded by both (both coded: "
            f"{', '.join(both) or 'none'})"
        )
    span = max(x.end for x in [*a, *b])  # both coded a tier: neither is empty
    n = max(1, math.ceil(span / slice_seconds - 1e-9))
    only_a, only_b = {x.tier for x in a} - set(both), {x.tier for x in b} - set(both)
    one_coder = {t: names[0] for t in only_a} | {t: names[1] for t in only_b}
    out = []
    for tier in chosen:
        sa, sb = slices(a, tier, n, slice_seconds), slices(b, tier, n, slice_seconds)
        agree = sum(x == y for x, y in zip(sa, sb, strict=True)) / n
        codes = {}
        for code in sorted({c for s in (*sa, *sb) for c in s.split("+")} - {NONE}):
            pa = [code in s.split("+") for s in sa]
            pb = [code in s.split("+") for s in sb]
            pct = sum(x == y for x, y in zip(pa, pb, strict=True)) / n
            ka = _kappa([str(x) for x in pa], [str(x) for x in pb])
            codes[code] = (ka, pct, sum(pa), sum(pb))
        out.append(TierAgreement(tier, n, _kappa(sa, sb), agree, codes))
    skipped = {} if tiers else dict(sorted(one_coder.items()))
    return Agreement(names[0], names[1], slice_seconds, out, skipped)


def format_agreement(result: Agreement) -> list[str]:
    """The lines ``yolo-robot agreement`` prints."""

    def k(v: float | None) -> str:
        return "undefined (one code only)" if v is None else f"{v:.3f}"

    lines = [f"{result.a} vs {result.b}, slices of {result.slice_seconds:g} s"]
    for tier, coder in result.one_coder.items():
        lines.append(f"tier {tier!r}: coded by {coder} only, not compared")
    for t in result.tiers:
        lines.append(
            f"tier {t.tier!r}: Cohen's kappa {k(t.kappa)}, agreement {t.percent:.1%} "
            f"over {t.slices} slices"
        )
        for code, (ka, pct, na, nb) in t.codes.items():
            lines.append(
                f"  {code}: kappa {k(ka)}, agreement {pct:.1%} "
                f"({na} slices by {result.a}, {nb} by {result.b})"
            )
    return lines
