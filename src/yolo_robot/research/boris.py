"""BORIS project files (``.boris``): the ethogram, subjects, and one observation per log.

BORIS imports observations from a project file, a JSON document (project format 7.0).
Its layout, as BORIS writes it: ``behaviors_conf`` (the ethogram: code, type "State event"
or "Point event", modifier sets), ``subjects_conf``, ``independent_variables`` and
``observations``, each holding ``events`` rows ``[time, subject, code, modifier, comment]``
(plus a frame index, "NA" here, for a media observation). A state event has no START/STOP
field there: BORIS pairs the occurrences of one subject, code and modifier in time order
(1st starts, 2nd stops…), so the intervals of one key must never overlap or touch: a stop
that would fall on the next start of the same key is put 1 ms earlier.

Modifiers: a robot behaviour carries the story phase (and, for creativity, the technique
first: ``mirror|climax``); a shape, the shape; a phase, its name; a sync flash, which
pattern. A modifier set with no value is written ``None``, as BORIS does.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

from yolo_robot import __version__
from yolo_robot.events import EventType, Key
from yolo_robot.research.model import FAULT_INSTANTS, Interval, SessionData, Tier, VideoSync
from yolo_robot.vocab import Phase, Role, Shape, Technique

__all__ = [
    "BORIS_PROJECT_VERSION",
    "BORIS_SOURCE",
    "ETHOGRAM",
    "SUBJECTS",
    "boris_open_checks",
    "boris_project",
    "check_boris_project",
    "observation_intervals",
    "probe_media",
    "write_boris_project",
]

BORIS_PROJECT_VERSION = "7.0"
STATE, POINT = "State event", "Point event"
_NONE = "None"  # BORIS's value for a modifier set left empty
_PHASES = [p.value for p in Phase.story()]
_MODIFIER_SETS: dict[str, list[str]] = {
    "technique": [t.value for t in Technique],
    "phase": _PHASES,
    "shape": [s.value for s in Shape.drawable()],
    "sync": ["start", "end"],
    "fault": list(FAULT_INSTANTS),
}
_ROBOT_ROLES = [r.value for r in Role if r is not Role.SYNC]
#: code -> (type, subject, description, modifier sets)
ETHOGRAM: dict[str, tuple[str, str, str, tuple[str, ...]]] = {
    **{
        role: (
            STATE,
            "robot",
            f"the robot plays a {role} behaviour (comment: its name)",
            (Key.TECHNIQUE.value, Key.PHASE.value)
            if role == Role.CREATIVITY.value
            else (Key.PHASE.value,),
        )
        for role in _ROBOT_ROLES
    },
    "touch": (STATE, "child", "the child holds the robot", ()),
    Tier.SHAPE.value: (
        STATE,
        "child",
        "a movement shape recognised from the child's hand",
        (Key.SHAPE.value,),
    ),
    Tier.PHASE.value: (
        STATE,
        "story",
        "story-arc phase of the robot's story clock",
        (Key.PHASE.value,),
    ),
    Tier.SYNC.value: (
        STATE,
        "robot",
        "a white video-sync flash of the robot's lights",
        (Tier.SYNC.value,),
    ),
    EventType.SENSOR_LOST.value: (
        STATE,
        "robot",
        "the optical sensor is lost: no shapes meanwhile",
        (),
    ),
    "fault": (POINT, "robot", "a robot fault at an instant (comment: what)", ("fault",)),
}
SUBJECTS: dict[str, str] = {
    "robot": "YOLO, the robot",
    "child": "the child playing with it",
    "story": "the robot's story clock (phases)",
}


#: (independent variable label, SessionData.setup key, description)
_VARIABLES: tuple[tuple[str, str, str], ...] = (
    ("participant", "participant", "pseudonymous participant id"),
    ("condition", "condition", "study condition"),
    ("session", "session", "yolo-robot session id"),
    ("experimenter", "experimenter", "experimenter code"),
    ("character", "character", "the character played"),
    ("character_sha256", "character_sha256", "SHA-256 of the character as played"),
    ("seed", "seed", "the session's random seed"),
    ("age", "age", "the child's age in years, or a band of years"),
    ("assent", "assent", "did the child assent (yes, no, not-asked)"),
)


def probe_media(video: Path) -> dict[str, Any] | None:
    """Length (s), fps, hasVideo, hasAudio of ``video`` measured by ffprobe, as BORIS keeps
    them; None when ffprobe is not installed or cannot read the file (BORIS then measures
    the video itself when the project is opened)."""
    exe = shutil.which("ffprobe")
    if exe is None or not video.exists():
        return None
    try:
        run = subprocess.run(
            [
                exe,
                "-v",
                "error",
                "-show_entries",
                "format=duration:stream=codec_type,avg_frame_rate",
                "-of",
                "json",
                str(video),
            ],
            capture_output=True,
            text=True,
            timeout=30,
            check=True,
        )
        data = json.loads(run.stdout)
        streams = data.get("streams") or []
        videos = [st for st in streams if st.get("codec_type") == "video"]
        num, _, den = (
            str(videos[0].get("avg_frame_rate", "0/1")).partition("/")
            if videos
            else (
                "0",
                "",
                "1",
            )
        )
        fps = float(num) / float(den or 1) if float(den or 1) else 0.0
        return {
            "length": float(data["format"]["duration"]),
            "fps": round(fps, 3),
            "hasVideo": bool(videos),
            "hasAudio": any(st.get("codec_type") == "audio" for st in streams),
        }
    except (OSError, subprocess.SubprocessError, ValueError, KeyError, TypeError):
        return None


def _key(iv: Interval) -> tuple[str, str, str, str]:
    """(subject, code, modifier, comment) of one interval."""
    if iv.tier == Tier.BEHAVIOR.value:
        code = iv.role if iv.role in _ROBOT_ROLES else Role.MANUAL.value
        phase = iv.phase if iv.phase in _PHASES else _NONE
        mods = f"{iv.technique or _NONE}|{phase}" if code == Role.CREATIVITY.value else phase
        comment = iv.value
        d = iv.detail
        if d.get("shape"):
            comment += f"; answers {d['shape']}"
            if d.get("shape_confidence") is not None:
                comment += f" (confidence {d['shape_confidence']}, {d.get('shape_window') or '?'})"
            if d.get("answered_with") and d.get("answered_with") != d.get("shape"):
                comment += f" with {d['answered_with']}"
        return ("robot", code, mods, comment)
    if iv.tier == Tier.TOUCH.value:
        return ("child", "touch", "", "")
    if iv.tier == Tier.SHAPE.value:
        d = iv.detail
        return (
            "child",
            Tier.SHAPE.value,
            iv.value,
            f"confidence {d.get('confidence')}, {d.get('window')}",
        )
    if iv.tier == Tier.PHASE.value:
        return ("story", Tier.PHASE.value, iv.value if iv.value in _PHASES else _NONE, "")
    if iv.tier == Tier.FAULT.value:
        text = str(iv.detail.get("text") or iv.value)
        if iv.value == "sensor lost":
            return ("robot", EventType.SENSOR_LOST.value, "", text)
        return ("robot", "fault", iv.value, text)
    return ("robot", Tier.SYNC.value, str(iv.detail.get("which") or _NONE), iv.value)


def _ethogram() -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {}
    for i, (code, (kind, subject, description, sets)) in enumerate(ETHOGRAM.items()):
        modifiers = {
            str(j): {"name": name, "type": 0, "values": list(_MODIFIER_SETS[name])}
            for j, name in enumerate(sets)
        }
        out[str(i)] = {
            "type": kind,
            "key": "",
            "code": code,
            "description": description,
            "color": "",
            "category": subject,
            "modifiers": modifiers or "",
            "excluded": "",
            "coding map": "",
        }
    return out


def _events(session: SessionData, sync: VideoSync, media: bool) -> list[list[Any]]:
    """Rows in time order; each interval gives a start and a stop row of one key."""
    by_key: dict[tuple[str, str, str], list[tuple[float, float, str]]] = {}
    for iv in session.intervals:
        subject, code, mods, comment = _key(iv)
        if iv.tier == Tier.PHASE.value and mods == _NONE:
            continue  # before the story starts: nothing to code
        if not sync.sees(iv):
            continue  # over before the video started
        start = round(max(0.0, sync(iv.onset)), 3)
        stop = round(max(0.0, sync(iv.end)), 3)
        by_key.setdefault((subject, code, mods), []).append((start, stop, comment))
    rows: list[tuple[float, int, list[Any]]] = []
    points = {code for code, (kind, *_) in ETHOGRAM.items() if kind == POINT}
    for key in [k for k in by_key if k[1] in points]:  # an instant: one row, no stop
        for on, _, comment in by_key.pop(key):
            rows.append((on, 1, [on, *key, comment, *(["NA"] if media else [])]))
    for (subject, code, mods), spans in by_key.items():
        spans.sort()
        last_stop = -1.0
        for i, (on, off, comment) in enumerate(spans):
            start = max(on, round(last_stop + 0.001, 3))
            nxt = spans[i + 1][0] if i + 1 < len(spans) else None
            # BORIS pairs by order: the spans of one key must not touch
            stop = off if nxt is None or off < nxt else round(nxt - 0.001, 3)
            stop = max(stop, round(start + 0.001, 3))
            last_stop = stop
            for t, order in ((start, 1), (stop, 0)):
                row: list[Any] = [t, subject, code, mods, comment]
                if media:
                    row.append("NA")
                rows.append((t, order, row))
    rows.sort(key=lambda r: (r[0], r[1]))
    return [row for _, _, row in rows]


def _observation_id(session: SessionData) -> str:
    return f"{session.participant or 'anonymous'}_{session.session_id}"


def boris_project(
    sessions: Sequence[SessionData],
    sync: VideoSync | Sequence[VideoSync] | None = None,
    *,
    video: Path | None = None,
    name: str = "yolo-robot sessions",
) -> dict[str, Any]:
    """The project document: one observation per session (a media one if ``video``)."""
    syncs = list(sync) if isinstance(sync, Sequence) else [sync or VideoSync()] * len(sessions)
    media = video is not None
    observations: dict[str, Any] = {}
    for s, vs in zip(sessions, syncs, strict=True):
        started = str(s.header.get("started_at") or "")
        try:
            date = datetime.fromisoformat(started).strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3]
        except ValueError:
            date = ""
        obs: dict[str, Any] = {
            "type": "MEDIA" if media else "LIVE",
            "date": date,
            "description": f"yolo-robot session {s.session_id} (character "
            f"{s.header.get('character', '?')}, seed {s.header.get('seed', '?')})",
            "time offset": 0.0,
            "events": _events(s, vs, media),
            "observation time interval": [0, 0],
            "independent_variables": {label: s.setup[key] for label, key, _ in _VARIABLES},
            "visualize_spectrogram": False,
            "visualize_waveform": False,
            "media_creation_date_as_offset": False,
            "media_scan_sampling_duration": 0,
            "image_display_duration": 1,
            "close_behaviors_between_videos": False,
        }
        if media and video is not None:
            path = str(video.resolve())
            obs["file"] = {"1": [path], **{str(i): [] for i in range(2, 9)}}
            info = probe_media(video)
            if info is not None:  # else left out: BORIS measures the video when it opens
                obs["media_info"] = {
                    "length": {path: info["length"]},
                    "fps": {path: info["fps"]},
                    "hasVideo": {path: info["hasVideo"]},
                    "hasAudio": {path: info["hasAudio"]},
                    "offset": {"1": 0.0},
                }
        else:
            obs["file"] = []
            obs["scan_sampling_time"] = 0
        observations[_observation_id(s)] = obs
    variables = {
        str(i): {
            "label": label,
            "description": description,
            "type": "text",
            "default value": "",
            "possible values": "",
        }
        for i, (label, _, description) in enumerate(_VARIABLES)
    }
    return {
        "project_name": name,
        "project_date": datetime.now().strftime("%Y-%m-%dT%H:%M:%S"),
        "project_description": f"exported by yolo-robot {__version__} from session logs",
        "project_format_version": BORIS_PROJECT_VERSION,
        "time_format": "s",
        "subjects_conf": {
            str(i): {"key": "", "name": n, "description": d}
            for i, (n, d) in enumerate(SUBJECTS.items())
        },
        "behaviors_conf": _ethogram(),
        "behavioral_categories": list(SUBJECTS),
        "behavioral_categories_config": {},
        "independent_variables": variables,
        "coding_map": {},
        "behaviors_coding_map": [],
        "converters": {},
        "observations": observations,
    }


def write_boris_project(
    sessions: Sequence[SessionData],
    path: Path,
    sync: VideoSync | Sequence[VideoSync] | None = None,
    *,
    video: Path | None = None,
) -> Path:
    doc = boris_project(sessions, sync, video=video, name=path.stem)
    path.write_text(json.dumps(doc, ensure_ascii=False, indent=1) + "\n", encoding="utf-8")
    return path


def observation_intervals(obs: dict[str, Any]) -> list[tuple[str, str, str, float, float]]:
    """(subject, code, modifier, start, stop) of an observation's state events, paired the
    way BORIS pairs them (per subject, code and modifier, in time order)."""
    open_: dict[tuple[str, str, str], float] = {}
    out = []
    for row in obs["events"]:
        t, subject, code, mods = float(row[0]), row[1], row[2], row[3]
        key = (subject, code, mods)
        if key in open_:
            out.append((subject, code, mods, open_.pop(key), t))
        else:
            open_[key] = t
    out.extend((s, c, m, t, t) for (s, c, m), t in open_.items())  # unpaired: flagged
    return out


def check_boris_project(path: Path) -> list[str]:
    """What BORIS checks when it opens a project and its observations: the format
    version, codes and subjects defined, modifiers from the code's sets, times in order,
    every state event paired. Returns the problems found (empty: it should open)."""
    p: list[str] = []
    doc = json.loads(path.read_text(encoding="utf-8"))
    if doc.get("project_format_version") != BORIS_PROJECT_VERSION:
        p.append(f"project_format_version is {doc.get('project_format_version')!r}")
    for key in ("behaviors_conf", "subjects_conf", "observations", "independent_variables"):
        if not isinstance(doc.get(key), dict):
            p.append(f"{key} missing or not an object")
    if p:
        return p
    ethogram = {b["code"]: b for b in doc["behaviors_conf"].values()}
    if len(ethogram) != len(doc["behaviors_conf"]):
        p.append("behaviour codes are not unique")
    subjects = {s["name"] for s in doc["subjects_conf"].values()}
    labels = {v["label"] for v in doc["independent_variables"].values()}
    for oid, obs in doc["observations"].items():
        media = obs.get("type") == "MEDIA"
        width = 6 if media else 5
        last = -1.0
        for n, row in enumerate(obs.get("events", [])):
            if len(row) != width:
                p.append(f"{oid} event {n}: {len(row)} fields, not {width}")
                continue
            t, subject, code, mods = row[0], row[1], row[2], row[3]
            if not isinstance(t, int | float) or t < last:
                p.append(f"{oid} event {n}: time {t!r} not a number in order")
                continue
            last = float(t)
            if subject and subject not in subjects:
                p.append(f"{oid} event {n}: subject {subject!r} not defined")
            b = ethogram.get(code)
            if b is None:
                p.append(f"{oid} event {n}: code {code!r} not in the ethogram")
                continue
            sets = b["modifiers"] if isinstance(b["modifiers"], dict) else {}
            values = mods.split("|") if mods else []
            if len(values) != len(sets):
                p.append(f"{oid} event {n}: {len(values)} modifier(s) for {len(sets)} set(s)")
            for v, ms in zip(values, sets.values(), strict=False):
                if v != _NONE and v not in ms["values"]:
                    p.append(f"{oid} event {n}: modifier {v!r} not in set {ms['name']!r}")
        for subject, code, mods, start, stop in observation_intervals(obs):
            if ethogram.get(code, {}).get("type") == STATE and not stop > start:
                p.append(f"{oid}: state {code!r} ({subject}, {mods}) at {start} is not stopped")
        missing = labels - set(obs.get("independent_variables", {}))
        if missing:
            p.append(f"{oid}: independent variables {sorted(missing)} have no value")
    return p + boris_open_checks(doc)


#: The BORIS source the checks below were ported from (olivierfriard/BORIS).
BORIS_SOURCE = "boris/project_functions.py @ 73bdf077 (2026-06-30)"


def boris_open_checks(doc: dict[str, Any]) -> list[str]:
    """What BORIS itself reports when it opens ``doc``, ported from its source
    (``open_project_json`` then ``check_project_integrity`` and ``check_state_events_obs``,
    ``BORIS_SOURCE``): coded behaviours and subjects defined, state events paired per
    subject, behaviour and modifier (BORIS toggles them, in any order), categories known,
    modifier values without stray spaces, timestamps within ±2³¹, observation ids without
    stray spaces, independent variables defined, the number of modifiers matching the
    sets, and every media file's length, fps, hasAudio and hasVideo in ``media_info``
    (which BORIS measures itself, on open, when an observation has no ``media_info``)."""
    out: list[str] = []
    ethogram = doc["behaviors_conf"]
    codes = {b["code"] for b in ethogram.values()}
    states = {b["code"] for b in ethogram.values() if "State" in b["type"]}
    categories = doc.get("behavioral_categories", [])
    for obs_id, obs in doc["observations"].items():
        events = obs.get("events", [])
        coded = {e[2] for e in events} - codes
        if coded:
            out.append(f"The following behaviors are not defined in the ethogram: {coded}")
        for subject in sorted({e[1] for e in events}):
            for code in sorted({e[2] for e in events if e[1] == subject} & states):
                open_: list[list[str]] = []
                for e in (e for e in events if e[2] == code and e[1] == subject):
                    key = [e[2], e[3]]
                    if key in open_:
                        open_.remove(key)
                    else:
                        open_.append(key)
                out += [f"{obs_id}: {k[0]} ({k[1]}) is not PAIRED for {subject}" for k in open_]
        for e in events:
            if not -2147483647 <= float(e[0]) <= 2147483647:
                out.append(f"{obs_id}: the timestamp {e[0]} is out of range")
        if obs_id != obs_id.strip():
            out.append(f"observation id {obs_id!r} has leading/trailing spaces")
        defined = {v["label"] for v in doc.get("independent_variables", {}).values()}
        for label in obs.get("independent_variables", {}):
            if label not in defined:
                out.append(f"the independent variable {label} is not defined")
        names = {s["name"] for s in doc["subjects_conf"].values()}
        for e in events:
            if e[1] and e[1] not in names:
                out.append(f"the coded subject {e[1]} is not defined")
        files = obs.get("file") or {}
        media_info = obs.get("media_info")
        if obs.get("type") == "MEDIA" and media_info is None:
            media_info = "measured by BORIS on open"  # open_project_json fills it
        for player in files if isinstance(files, dict) else []:
            for media in files[player]:
                if isinstance(media_info, str):
                    continue
                for info in ("length", "fps", "hasAudio", "hasVideo"):
                    if media not in (media_info or {}).get(info, {}):
                        out.append(f"{obs_id}: the media file {media} has no {info} info")
        for n, e in enumerate(events):
            b = next((b for b in ethogram.values() if b["code"] == e[2]), None)
            if b is None or (not e[3] and not b["modifiers"]):
                continue
            if len(e[3].split("|")) != len(b["modifiers"]):
                out.append(f"{obs_id} event #{n}: modifiers {e[3]!r} do not match the sets")
    for b in ethogram.values():
        if b.get("category") and b["category"] not in categories:
            out.append(f"the behavior {b['code']} belongs to an unknown category")
        mods = b["modifiers"] if isinstance(b["modifiers"], dict) else {}
        for m in mods.values():
            for value in m["values"]:
                code = value.split(" (")[0]
                if code.strip() != code:
                    out.append(f"modifier {code!r} has leading/trailing spaces")
    return out
