"""ELAN export (.eaf, written by pympi-ling) and an offline structural check of EAF 3.0.

Tiers: ``robot behaviour`` (the behaviour's name) with two symbolic-association children,
``robot role`` and ``robot technique``; ``child touch``; ``shape``; ``phase``; ``sync``;
``robot faults`` (a lost sensor as a span, other faults as 1 ms instants).
Times are whole milliseconds of video time (``VideoSync``); the video is linked, so the
file opens next to it ready to code. The EAF XSD is not shipped by any installed package
and there is no network, so ``check_eaf`` verifies what the schema and ELAN require of the
parts written here, structurally (element order, required attributes, unique ids,
references that resolve, start < end, time slots in time order, ``lastUsedAnnotation``);
it is not XSD validation (docs/study.md says what is and is not verified).
"""

from __future__ import annotations

import mimetypes
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from yolo_robot.events import Key
from yolo_robot.research.model import Interval, SessionData, Tier, VideoSync

__all__ = ["EAF_TIERS", "check_eaf", "eaf_ms", "write_eaf"]

#: tier id -> the model tier it shows
EAF_TIERS: dict[str, str] = {
    "robot behaviour": "behaviour",
    "child touch": "touch",
    Tier.SHAPE.value: Tier.SHAPE.value,
    Tier.PHASE.value: Tier.PHASE.value,
    Tier.SYNC.value: Tier.SYNC.value,
    "robot faults": "fault",
}
_ROLE_TIER, _TECHNIQUE_TIER = "robot role", "robot technique"
#: Symbolic children: the shape a creativity response answered; a shape's confidence/window.
_ANSWERED_TIER, _CONFIDENCE_TIER, _WINDOW_TIER = (
    "robot answered shape",
    "shape confidence",
    "shape window",
)
_EAF_VERSION = "3.0"
_SCHEMA = "http://www.mpi.nl/tools/elan/EAFv3.0.xsd"


def eaf_ms(t: float) -> int:
    """Video seconds → whole milliseconds (never negative: ELAN's time starts at 0)."""
    return max(0, round(t * 1000))


def _span(iv: Interval, sync: VideoSync) -> tuple[int, int]:
    start, end = eaf_ms(sync(iv.onset)), eaf_ms(sync(iv.end))
    return start, max(end, start + 1)  # ELAN needs start < end


def write_eaf(
    session: SessionData,
    path: Path,
    sync: VideoSync | None = None,
    *,
    video: Path | None = None,
) -> Path:
    """Write the session's tiers to ``path`` as EAF 3.0, linking ``video`` if given."""
    from pympi.Elan import Eaf, to_eaf

    sync = sync or VideoSync()
    eaf: Any = Eaf(author="yolo-robot")
    eaf.adocument.update(
        {"VERSION": _EAF_VERSION, "FORMAT": _EAF_VERSION, "xsi:noNamespaceSchemaLocation": _SCHEMA}
    )
    eaf.add_linguistic_type("yolo-interval")
    eaf.add_linguistic_type("yolo-label", constraints="Symbolic_Association", timealignable=False)
    for tier_id in EAF_TIERS:
        eaf.add_tier(tier_id, ling="yolo-interval")
    eaf.add_tier(_ROLE_TIER, ling="yolo-label", parent="robot behaviour")
    eaf.add_tier(_TECHNIQUE_TIER, ling="yolo-label", parent="robot behaviour")
    eaf.add_tier(_ANSWERED_TIER, ling="yolo-label", parent="robot behaviour")
    eaf.add_tier(_CONFIDENCE_TIER, ling="yolo-label", parent=Tier.SHAPE.value)
    eaf.add_tier(_WINDOW_TIER, ling="yolo-label", parent=Tier.SHAPE.value)
    eaf.remove_tier("default")
    eaf.remove_linguistic_type("default-lt")
    setup = session.setup
    for prop, value in (
        ("yolo:session_id", session.session_id),
        ("yolo:participant_id", session.participant),
        ("yolo:condition", session.condition),
        ("yolo:experimenter", setup["experimenter"]),
        ("yolo:character", setup["character"]),
        ("yolo:character_sha256", setup["character_sha256"]),
        ("yolo:seed", setup["seed"]),
        ("yolo:software", setup["software"]),
        ("yolo:age", setup["age"]),
        ("yolo:assent", setup["assent"]),
        ("yolo:guardian_consent", setup["guardian_consent"]),
        ("yolo:video_offset_s", f"{sync.offset:.6f}"),
        ("yolo:video_scale", f"{sync.scale:.9f}"),
    ):
        eaf.add_property(prop, value)
    if video is not None:
        mime = mimetypes.guess_type(video.name)[0] or "video/mp4"
        eaf.add_linked_file(video.resolve().as_uri(), relpath=f"./{video.name}", mimetype=mime)
    for tier_id, tier in EAF_TIERS.items():
        last_end = -1
        for iv in session.tier(tier):
            if not sync.sees(iv):
                continue
            start, end = _span(iv, sync)
            start = max(start, last_end)  # no overlap within a tier, even after rounding
            if end <= start:
                end = start + 1
            label = str(iv.detail.get("text") or iv.value) if tier == "fault" else iv.value
            eaf.add_annotation(tier_id, start, end, label)
            last_end = end
            mid = (start + end) // 2
            if tier == "behaviour":
                eaf.add_ref_annotation(_ROLE_TIER, tier_id, mid, iv.role)
                if iv.technique:
                    eaf.add_ref_annotation(_TECHNIQUE_TIER, tier_id, mid, iv.technique)
                if iv.detail.get("shape"):
                    eaf.add_ref_annotation(_ANSWERED_TIER, tier_id, mid, _answered(iv))
            elif tier == Tier.SHAPE.value:
                conf = iv.detail.get(Key.CONFIDENCE)
                if conf is not None:
                    eaf.add_ref_annotation(_CONFIDENCE_TIER, tier_id, mid, str(conf))
                if iv.detail.get("window"):
                    eaf.add_ref_annotation(_WINDOW_TIER, tier_id, mid, str(iv.detail["window"]))
    _in_time_order(eaf)
    to_eaf(str(path), eaf)
    return path


def _answered(iv: Interval) -> str:
    """``spikes (confidence 0.91, held)``: the child's shape a response answered."""
    d = iv.detail
    extra = [f"confidence {d['shape_confidence']}"] if d.get("shape_confidence") is not None else []
    if d.get("shape_window"):
        extra.append(str(d["shape_window"]))
    return str(d["shape"]) + (f" ({', '.join(extra)})" if extra else "")


def _in_time_order(eaf: Any) -> None:
    """Number time slots in time order and annotations from a1 in document order, and set
    ``lastUsedAnnotation``, as ELAN's own files have them (pympi numbers slots in the
    order annotations were added, tier after tier, and starts annotations at a2)."""
    slots = sorted(eaf.timeslots.items(), key=lambda kv: (kv[1], int(kv[0][2:])))
    ts = {old: f"ts{i}" for i, (old, _) in enumerate(slots, start=1)}
    eaf.timeslots = {ts[old]: value for old, value in slots}
    order = sorted(eaf.tiers.items(), key=lambda kv: kv[1][3])
    aid: dict[str, str] = {}
    for _, (aligned, refs, _attrs, _n) in order:
        for a in list(aligned) + list(refs):
            aid[a] = f"a{len(aid) + 1}"
    for _, (aligned, refs, _attrs, _n) in order:
        new_aligned = {aid[a]: (ts[r1], ts[r2], v, svg) for a, (r1, r2, v, svg) in aligned.items()}
        new_refs = {
            aid[a]: (aid[ref], v, aid.get(prev) if prev else prev, svg)
            for a, (ref, v, prev, svg) in refs.items()
        }
        aligned.clear()
        aligned.update(new_aligned)
        refs.clear()
        refs.update(new_refs)
    eaf.annotations = {aid[a]: t for a, t in eaf.annotations.items()}
    eaf.maxaid = len(aid)
    eaf.properties = [p for p in eaf.properties if p[0] != "lastUsedAnnotation"]
    eaf.properties.insert(0, ("lastUsedAnnotation", len(aid)))


_ORDER = (
    "LICENSE",
    "HEADER",
    "TIME_ORDER",
    "TIER",
    "LINGUISTIC_TYPE",
    "LOCALE",
    "LANGUAGE",
    "CONSTRAINT",
    "CONTROLLED_VOCABULARY",
    "LEXICON_REF",
    "EXTERNAL_REF",
)
_STEREOTYPES = ("Time_Subdivision", "Symbolic_Subdivision", "Symbolic_Association", "Included_In")


def check_eaf(path: Path) -> list[str]:
    """Problems that would make ``path`` invalid EAF 3.0 or unreadable by ELAN (empty: ok)."""
    p: list[str] = []
    root = ET.parse(path).getroot()
    if root.tag != "ANNOTATION_DOCUMENT":
        return [f"root is {root.tag}, not ANNOTATION_DOCUMENT"]
    p += [
        f"ANNOTATION_DOCUMENT lacks {a}"
        for a in ("AUTHOR", "DATE", "VERSION")
        if a not in root.attrib
    ]
    if root.get("VERSION") != _EAF_VERSION:
        p.append(f"VERSION is {root.get('VERSION')}, not {_EAF_VERSION}")
    ranks = [(_ORDER.index(c.tag) if c.tag in _ORDER else -1) for c in root]
    if -1 in ranks:
        p.append(f"unknown element(s): {[c.tag for c in root if c.tag not in _ORDER]}")
    if ranks != sorted(ranks):
        p.append("top-level elements are not in the schema's order")
    if [c.tag for c in root].count("HEADER") != 1 or [c.tag for c in root].count("TIME_ORDER") != 1:
        p.append("needs exactly one HEADER and one TIME_ORDER")
    ids: set[str] = set()

    def new_id(value: str | None, what: str) -> None:
        if not value:
            p.append(f"{what} without id")
        elif value in ids:
            p.append(f"duplicate id {value}")
        else:
            ids.add(value)

    for md in root.iter("MEDIA_DESCRIPTOR"):
        p += [f"MEDIA_DESCRIPTOR lacks {a}" for a in ("MEDIA_URL", "MIME_TYPE") if not md.get(a)]
    slots: dict[str, int | None] = {}
    last_value = -1
    for ts in root.iter("TIME_SLOT"):
        v = ts.get("TIME_VALUE")
        if v is not None and v.isdigit():
            if int(v) < last_value:
                p.append(f"TIME_SLOT {ts.get('TIME_SLOT_ID')}: {v} ms comes after {last_value} ms")
            last_value = int(v)
        sid = ts.get("TIME_SLOT_ID")
        new_id(sid, "TIME_SLOT")
        value = ts.get("TIME_VALUE")
        if value is not None and not value.isdigit():
            p.append(f"TIME_SLOT {sid}: TIME_VALUE {value!r} is not a whole number ≥ 0")
        slots[sid or ""] = int(value) if value is not None and value.isdigit() else None
    types: dict[str, ET.Element] = {}
    for lt in root.findall("LINGUISTIC_TYPE"):
        lid = lt.get("LINGUISTIC_TYPE_ID")
        if not lid:
            p.append("LINGUISTIC_TYPE without LINGUISTIC_TYPE_ID")
            continue
        types[lid] = lt
        c = lt.get("CONSTRAINTS")
        if c is not None and c not in _STEREOTYPES:
            p.append(f"LINGUISTIC_TYPE {lid}: unknown constraint {c}")
    tiers = {t.get("TIER_ID"): t for t in root.findall("TIER")}
    if len(tiers) != len(root.findall("TIER")) or None in tiers:
        p.append("TIER ids missing or not unique")
    owner: dict[str, str] = {}
    refs: list[tuple[str, str, str]] = []
    for tid, tier in tiers.items():
        lt_ref = tier.get("LINGUISTIC_TYPE_REF")
        if lt_ref not in types:
            p.append(f"TIER {tid}: LINGUISTIC_TYPE_REF {lt_ref!r} is not defined")
            continue
        parent = tier.get("PARENT_REF")
        if parent is not None and parent not in tiers:
            p.append(f"TIER {tid}: PARENT_REF {parent!r} is not a tier")
        symbolic = types[lt_ref].get("CONSTRAINTS") in (
            "Symbolic_Association",
            "Symbolic_Subdivision",
        )
        if symbolic and parent is None:
            p.append(f"TIER {tid}: a symbolic tier needs a parent")
        for ann in tier.findall("ANNOTATION"):
            kids = list(ann)
            if len(kids) != 1 or kids[0].tag not in ("ALIGNABLE_ANNOTATION", "REF_ANNOTATION"):
                p.append(f"TIER {tid}: ANNOTATION must hold one alignable or ref annotation")
                continue
            a = kids[0]
            aid = a.get("ANNOTATION_ID")
            new_id(aid, "annotation")
            owner[aid or ""] = tid or ""
            if len(a.findall("ANNOTATION_VALUE")) != 1:
                p.append(f"annotation {aid}: needs one ANNOTATION_VALUE")
            if a.tag == "ALIGNABLE_ANNOTATION":
                if symbolic:
                    p.append(f"annotation {aid}: alignable on symbolic tier {tid}")
                r1, r2 = a.get("TIME_SLOT_REF1"), a.get("TIME_SLOT_REF2")
                if r1 not in slots or r2 not in slots:
                    p.append(f"annotation {aid}: time slot reference does not resolve")
                    continue
                v1, v2 = slots[r1 or ""], slots[r2 or ""]
                if v1 is not None and v2 is not None and not v1 < v2:
                    p.append(f"annotation {aid}: start {v1} ms is not before end {v2} ms")
            else:
                if not symbolic:
                    p.append(f"annotation {aid}: ref annotation on time-aligned tier {tid}")
                refs.append((aid or "", a.get("ANNOTATION_REF") or "", parent or ""))
    for aid, ref, parent in refs:
        if owner.get(ref) != parent:
            p.append(f"annotation {aid}: ANNOTATION_REF {ref!r} is not on the parent tier")
    numbers = [int(a[1:]) for a in owner if a[:1] == "a" and a[1:].isdigit()]
    last_used = [pr.text for pr in root.iter("PROPERTY") if pr.get("NAME") == "lastUsedAnnotation"]
    if numbers and last_used != [str(max(numbers))]:
        p.append(f"lastUsedAnnotation is {last_used}, not {max(numbers)} (the highest id)")
    return p
