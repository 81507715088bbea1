"""The event declarations of yolo_robot.events are the one description of the log: the
reader's checks come from them, docs/log-schema.md is tested against them, and no other
module spells an event type, a role, a trigger or an end reason as a string."""

from __future__ import annotations

import ast
import re
from collections import Counter
from pathlib import Path

import pytest

from yolo_robot import log
from yolo_robot.events import EVENTS, EndReason, EventType, Trigger
from yolo_robot.vocab import Role

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src" / "yolo_robot"
#: Fields every event has (docs/log-schema.md "Fields of every event"), and ``cause``.
_COMMON = {"seq", "t", "wall", "type", "cause"}

_VALUES: dict[str, set[str]] = {}
for _enum in (EventType, Role, Trigger, EndReason):
    for _member in _enum:
        _VALUES.setdefault(_member.value, set()).add(_enum.__name__)
_FIELDS = {f.name for spec in EVENTS.values() for f in spec.fields}

#: The same word for another concept, which the scan cannot tell apart: (module, word) →
#: how many times. Exact, so a new literal fails and a removed one must be struck off.
_OTHER_CONCEPTS: dict[tuple[str, str], int] = {
    # commands of the page, the hub and scenario actions ("stop", "release", "hold")
    ("web/protocol.py", "release"): 3,
    ("web/protocol.py", "stop"): 2,
    ("web/app.py", "stop"): 1,
    ("hub/robot.py", "stop"): 2,
    ("hub/app.py", "stop"): 2,
    ("hub/collector.py", "stop"): 2,
    ("scenario.py", "release"): 4,
    ("body/sim.py", "release"): 1,
    # the error reply's ``type`` of the web protocol, ffprobe's log level
    ("web/protocol.py", "error"): 1,
    ("research/boris.py", "error"): 1,
    # field and column names (a scenario's shape, an export's columns, a behaviour's
    # parameter, a CLI option, a table header, a device_error's ``then``)
    ("scenario.py", "shape"): 4,
    ("research/exports.py", "phase"): 1,
    ("research/exports.py", "shape"): 1,
    ("behaviors/motion.py", "shape"): 1,
    ("apps/options.py", "sync"): 2,
    ("apps/shapes_cli.py", "shape"): 1,
    ("session.py", "stop"): 1,
    ("research/replay.py", "sync"): 1,
    ("provenance.py", "release"): 1,
    ("research/share.py", "release"): 1,
    # a function's name in ``__all__``; a scenario action
    ("launch.py", "time_limit"): 1,
    ("web/design.py", "release"): 1,
}


def _literals(path: Path) -> Counter[str]:
    """Event-type / role / trigger / end-reason values spelled in ``path``, outside
    docstrings; a declared field name used as a key (``r["shape"]``, ``r.get("phase")``, a
    dict's key) is a field, not a value."""
    tree = ast.parse(path.read_text("utf-8"))
    skip: set[int] = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (
            isinstance(node, ast.Module | ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef)
            and body
            and isinstance(body[0], ast.Expr)
            and isinstance(body[0].value, ast.Constant)
        ):
            skip.add(id(body[0].value))
    keys: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Constant):
            keys.add(id(node.slice))
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr in ("get", "pop", "setdefault")
            and node.args
        ):
            keys.add(id(node.args[0]))
        elif isinstance(node, ast.Dict):
            keys.update(id(k) for k in node.keys if k is not None)
    found: Counter[str] = Counter()
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Constant) and isinstance(node.value, str)):
            continue
        value = node.value
        if value not in _VALUES or id(node) in skip:
            continue
        if id(node) in keys and (value in _FIELDS or _VALUES[value] == {"EventType"}):
            continue
        found[value] += 1
    return found


def test_no_event_type_role_trigger_or_end_reason_is_spelled_outside_the_declarations() -> None:
    found: dict[tuple[str, str], int] = {}
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel in ("events.py", "vocab.py"):
            continue
        for value, n in _literals(path).items():
            found[(rel, value)] = n
    strays = {k: n for k, n in found.items() if _OTHER_CONCEPTS.get(k) != n}
    gone = {k: n for k, n in _OTHER_CONCEPTS.items() if k not in found}
    assert not strays, f"use the enums of yolo_robot.events / vocab.Role: {strays}"
    assert not gone, f"strike these off _OTHER_CONCEPTS: {gone}"


def test_the_scan_catches_a_literal(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text(
        '"""Doc: touch_end."""\n'
        'def f(r):\n    """story_end"""\n'
        '    return r["shape"], r.get("phase"), r["type"] == "touch_end", r.get("role") == "idle"\n'
    )
    assert _literals(module) == Counter({"touch_end": 1, "idle": 1})


def test_the_readers_checks_come_from_the_declarations() -> None:
    for kind, spec in EVENTS.items():
        required = {f.name for f in spec.fields if f.required}
        assert set(log._REQUIRED.get(kind, {})) == required, kind
        checked = {f.name for f in spec.fields if not f.required and f.check is not None}
        assert set(log._OPTIONAL.get(kind, {})) == checked, kind
    assert set(EVENTS) == set(EventType)


def _sections() -> dict[str, str]:
    """docs/log-schema.md's text under each ``### `type` `` heading, by event type."""
    text = (ROOT / "docs" / "log-schema.md").read_text("utf-8")
    parts = re.split(r"^### (.*)$", text, flags=re.MULTILINE)
    out: dict[str, str] = {}
    for heading, body in zip(parts[1::2], parts[2::2], strict=True):
        for kind in re.findall(r"`(\w+)`", heading):
            if kind in {t.value for t in EventType}:
                out[kind] = body.split("\n## ")[0]
    return out


def test_the_schema_page_documents_every_declared_field() -> None:
    sections = _sections()
    assert set(sections) == {t.value for t in EventType}
    for kind, spec in EVENTS.items():
        missing = [f.name for f in spec.fields if f"`{f.name}`" not in sections[kind]]
        assert not missing, f"docs/log-schema.md, {kind}: fields not documented: {missing}"


@pytest.mark.parametrize("kind", ["session_start", "shape", "path", "behavior_start"])
def test_the_schema_pages_field_tables_list_only_declared_fields(kind: str) -> None:
    rows = re.findall(r"^\| ([^|]+) \|", _sections()[kind], flags=re.MULTILINE)
    named = {n for cell in rows for n in re.findall(r"`(\w+)`", cell)}
    declared = set(EVENTS[EventType(kind)].names()) | _COMMON
    assert named and named <= declared, named - declared
