"""Every reader is total: arbitrary and mutated input ends valid or in the project's error.

One property-based test per reader — character, scenario, robot config, trace file, model
file, session log, web message. Each feeds bounded random bytes, mutations of a real file
(bytes flipped, cut, inserted: huge numbers, deep nesting, control characters, latin-1) and
structured nonsense; the reader must return, or raise a ``YoloError`` whose message names
the source. Any other exception, or a hang (hypothesis' deadline), fails the test.
``benchmarks/bad_input.py`` runs the same kinds of cases through the commands and prints
the table of outcomes.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from yolo_robot.errors import YoloError

FUZZ = settings(
    max_examples=60,
    deadline=5000,  # ms per example: a hang fails, a slow shared CI machine does not
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

#: Things that broke readers before: each is inserted somewhere in a real file.
NASTY = [
    b"9" * 400,
    b"9" * 5000,
    b"1e400",
    b"[" * 2000,
    b"{" * 2000,
    b'"\\u001b[2J"',
    b'"\\ud800"',
    b"\xe9",
    b"\x00",
    b"\n",
    b"-",
    b"nan",
    b"NaN",
    b"true",
    b"[]",
    b"{}",
]


def mutated(original: bytes) -> st.SearchStrategy[bytes]:
    """``original`` with a few edits: a nasty token inserted, bytes replaced, cut short."""
    n = len(original)

    @st.composite
    def edit(draw: Callable[..., Any]) -> bytes:
        data = bytearray(original)
        for _ in range(draw(st.integers(1, 3))):
            at = draw(st.integers(0, max(len(data) - 1, 0)))
            how = draw(st.integers(0, 3))
            if how == 0:
                data[at:at] = draw(st.sampled_from(NASTY))
            elif how == 1 and data:
                data[at] = draw(st.integers(0, 255))
            elif how == 2:
                del data[at:]
            else:
                data[at:at] = draw(st.binary(max_size=20))
        return bytes(data)

    return st.one_of(edit(), st.binary(max_size=min(4 * n, 4000)))


def check(read: Callable[[Path], object], path: Path, data: bytes, name: str = "") -> None:
    path.write_bytes(data)
    try:
        read(path)
    except YoloError as exc:
        assert (name or str(path)) in str(exc), f"the error does not name the source: {exc}"


@pytest.fixture(scope="module")
def tmp(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


def _shipped(package: str, folder: str) -> list[bytes]:
    root = resources.files(package) / folder
    return [f.read_bytes() for f in sorted(root.iterdir(), key=str) if f.name.endswith(".toml")]


CHARACTERS = _shipped("yolo_robot.characters", "data")
SCENARIOS = _shipped("yolo_robot", "scenarios")


@FUZZ
@given(st.sampled_from(CHARACTERS).flatmap(mutated))
def test_character_reader_is_total(tmp: Path, data: bytes) -> None:
    from yolo_robot.characters import load_character

    check(load_character, tmp / "fuzz-character.toml", data, "fuzz-character.toml")


@FUZZ
@given(st.sampled_from(SCENARIOS).flatmap(mutated))
def test_scenario_reader_is_total(tmp: Path, data: bytes) -> None:
    from yolo_robot.scenario import load_scenario

    check(load_scenario, tmp / "fuzz-scenario.toml", data, "fuzz-scenario.toml")


@FUZZ
@given(mutated(__import__("yolo_robot.body.config").body.config.example_toml().encode()))
def test_robot_config_reader_is_total(tmp: Path, data: bytes) -> None:
    from yolo_robot.body.config import load_config

    check(load_config, tmp / "fuzz-robot.toml", data)


_TRACES = (
    b'{"label": "spikes", "points": [[0, 0], [5, 7], [9, 2], [12, 12]], "source": "a"}\n'
    b'{"label": "straight", "points": [[0, 0], [1, 1]], "timestamps": [0, 0.1]}\n'
)
_ORIGINAL = b"[(0, 0), (5, 7), (9, 2), (12, 12), 'spikes']\n[(1, 1), (2, 2), 'straight']\n"


@FUZZ
@given(st.one_of(mutated(_TRACES), mutated(_ORIGINAL)), st.sampled_from([".jsonl", ".txt"]))
def test_trace_reader_is_total(tmp: Path, data: bytes, ext: str) -> None:
    from yolo_robot.shapes.datasets import read_traces

    check(read_traces, tmp / f"fuzz-traces{ext}", data)


def _model_bytes() -> bytes:
    from yolo_robot.shapes.model import DEFAULT_MODEL

    return (resources.files("yolo_robot.shapes") / "models" / DEFAULT_MODEL).read_bytes()


@settings(FUZZ, max_examples=25)
@given(data=st.data())
def test_model_reader_is_total(tmp: Path, data: st.DataObject) -> None:
    from yolo_robot.shapes.model import load_recognizer

    model_bytes = _model_bytes()
    n = len(model_bytes)
    cut = data.draw(st.integers(0, n))
    blob = bytearray(model_bytes[:cut])
    for at in data.draw(st.lists(st.integers(0, max(cut - 1, 0)), max_size=8)):
        if blob:
            blob[at] = data.draw(st.integers(0, 255))
    check(load_recognizer, tmp / "fuzz-model.npz", bytes(blob))


@pytest.fixture(scope="module")
def session_log(tmp: Path) -> Path:
    from tests.research.research_helpers import run_session

    return run_session(tmp, "taps")


_EVENT_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**30), 10**30),
    st.floats(allow_nan=False),
    st.text(max_size=10),
    st.lists(st.integers(), max_size=3),
)


@settings(FUZZ, max_examples=40)
@given(data=st.data())
def test_session_log_reader_is_total(tmp: Path, session_log: Path, data: st.DataObject) -> None:
    from yolo_robot.log import read_log
    from yolo_robot.research.model import load_session

    original = session_log.read_bytes()
    lines = original.splitlines()
    how = data.draw(st.integers(0, 2))
    if how == 0:  # bytes of the file mutated
        blob = data.draw(mutated(original[:3000]))
    elif how == 1:  # one event's field replaced by something of another type
        i = data.draw(st.integers(0, len(lines) - 1))
        record = json.loads(lines[i])
        key = data.draw(st.sampled_from(sorted(record)))
        record[key] = data.draw(_EVENT_VALUES)
        lines[i] = json.dumps(record).encode()
        blob = b"\n".join(lines) + b"\n"
    else:  # one line replaced by a line of junk
        i = data.draw(st.integers(0, len(lines) - 1))
        lines[i] = data.draw(st.sampled_from(NASTY)) + data.draw(st.binary(max_size=30))
        blob = b"\n".join(lines) + b"\n"
    path = tmp / "fuzz-log.jsonl"

    def read(p: Path) -> None:
        list(read_log(p))
        load_session(p)  # what report, replay and every export build on

    check(read, path, blob)


@pytest.fixture(scope="module")
def panel() -> Iterator[Any]:
    pytest.importorskip("starlette")
    from yolo_robot.web.controller import PanelController

    controller = PanelController("exuberant", seed=3)
    yield controller
    controller.shutdown()


_MESSAGE_VALUES = st.one_of(
    _EVENT_VALUES,
    st.just(10**400),
    st.text(alphabet=st.characters(codec=None), max_size=20),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


@settings(FUZZ, max_examples=150)
@given(
    st.one_of(
        st.binary(max_size=300),
        st.text(max_size=300),
        st.builds(
            lambda kind, fields: {"type": kind, **fields},
            st.sampled_from(
                [
                    "hold",
                    "release",
                    "move",
                    "start",
                    "stop",
                    "speed",
                    "pause",
                    "character",
                    "upload",
                    "play",
                    "study",
                    "ping",
                    "nope",
                ]
            ),
            st.dictionaries(
                st.sampled_from(
                    [
                        "dx",
                        "dy",
                        "value",
                        "paused",
                        "name",
                        "filename",
                        "text",
                        "behavior",
                        "participant",
                        "condition",
                        "id",
                        "x",
                    ]
                ),
                _MESSAGE_VALUES,
                max_size=3,
            ),
        ).map(lambda m: json.dumps(m, default=str)),
        st.integers(1, 3000).map(lambda n: "[" * n + "]" * n),
    )
)
def test_web_message_reader_is_total(panel: Any, raw: str | bytes) -> None:
    from yolo_robot.web.protocol import handle, parse_message

    try:
        command = parse_message(raw)
    except YoloError:
        return
    reply = handle(panel, command)  # a project error becomes an error reply, nothing else
    assert reply["type"] in ("ok", "error")
    json.dumps(reply, ensure_ascii=False).encode("utf-8")  # the reply can be sent


def test_the_documented_limits_are_the_readers_limits() -> None:
    from yolo_robot import checks, log
    from yolo_robot.shapes import datasets, model
    from yolo_robot.web import protocol

    doc = (Path(__file__).parents[2] / "docs" / "files.md").read_text(encoding="utf-8")
    table = doc.split("## Limits", 1)[1].split("\n\n", 2)[1]
    mib = 1024 * 1024
    assert 1 * mib == checks.MAX_FILE_BYTES and table.count("| 1 MiB | 32 levels |") == 3
    assert checks.MAX_DEPTH == 32
    assert 256 * mib == datasets.MAX_TRACE_FILE_BYTES and "| 256 MiB |" in table
    assert datasets.MAX_COORDINATE == 1e9 and "coordinates ±1e9 counts" in table
    assert 64 * mib == model.MAX_MODEL_BYTES and "| 64 MiB |" in table
    assert 512 * mib == log.MAX_LOG_BYTES and "| 512 MiB |" in table
    assert log.MAX_SESSION_SECONDS == 1e7 and "`t` 0–1e7 s" in table
    assert protocol.MAX_MESSAGE_BYTES // 1024 == 260 and "| 260 KiB" in table
