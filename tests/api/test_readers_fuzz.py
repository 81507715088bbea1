"""Every reader is total: arbitrary and mutated input ends valid or in the project's error.

One property-based test per reader — character, scenario, robot config, trace file, model
file, session log, web message. Each feeds bounded random bytes, mutations of a real file
(bytes flipped, cut, inserted: huge numbers, deep nesting, control characters, latin-1) and
structured nonsense; the reader must return, or raise a ``YoloError`` whose message names
the source. Any other exception, or a hang (hypothesis' deadline), fails the test.
``tests/tools/bad_input.py`` runs the same kinds of cases through the commands and prints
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
    pytest.importorskip("starlette", reason="pip install 'yolo-robot[web]'")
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


# -- every option of every command -------------------------------------------------------------
def _leaf_commands() -> list[tuple[tuple[str, ...], Any]]:
    import argparse

    from yolo_robot.apps.cli import build_parser

    out: list[tuple[tuple[str, ...], Any]] = []

    def walk(parser: argparse.ArgumentParser, path: tuple[str, ...]) -> None:
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not subs:
            out.append((path, parser))
        for a in subs:
            for name, sub in a.choices.items():
                if not any(sub is p for _, p in out):
                    walk(sub, (*path, name))

    walk(build_parser(), ())
    return out


def _options() -> list[tuple[tuple[str, ...], str, int]]:
    """(command, option, how many values it takes) for every option that takes a value."""
    out = []
    for path, parser in _leaf_commands():
        for a in parser._actions:
            if a.option_strings and a.nargs != 0 and a.dest != "help":
                out.append((path, a.option_strings[-1], a.nargs if isinstance(a.nargs, int) else 1))
    return out


OPTIONS = _options()
_VALUES = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "1e400", "9" * 5000, "-1", "0", "1e-300", "\x1b[2J"]),
    st.text(max_size=30),
    st.floats().map(repr),
    st.integers(-(10**40), 10**40).map(str),
)


@settings(FUZZ, max_examples=300)
@given(st.sampled_from(OPTIONS), _VALUES)
def test_every_option_of_every_command_is_total(
    option: tuple[tuple[str, ...], str, int], value: str
) -> None:
    """Parsing (every check the options' types make) ends parsed or in a usage message;
    a number it takes is finite (``nan`` compares false with every bound)."""
    import contextlib
    import io
    import math

    from yolo_robot.apps.cli import build_parser

    path, opt, count = option
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            args = build_parser().parse_known_args([*path, opt, *[value] * count])[0]
        except SystemExit as exc:
            assert exc.code != 0 and err.getvalue().strip(), "refused without a message"
            return
    for v in vars(args).values():
        for x in v if isinstance(v, list) else [v]:
            assert not (isinstance(x, float) and not math.isfinite(x)), (opt, value, x)


# -- deleting a participant, two children with any file names -------------------------------------
@pytest.fixture(scope="module")
def two_children(tmp: Path) -> tuple[Path, Path]:
    from tests.research.research_helpers import run_session
    from yolo_robot.research.study import StudyInfo

    return (
        run_session(
            tmp / "p07",
            "taps",
            seed=1,
            study=StudyInfo("P07", study_mode=True, consent_date="2026-12-01"),
        ),
        run_session(
            tmp / "p08",
            "taps",
            seed=2,
            study=StudyInfo("P08", study_mode=True, consent_date="2026-12-01"),
        ),
    )


_NAME = st.text(alphabet=st.sampled_from("abs1[]*?.-_ ()P078"), min_size=1, max_size=12).filter(
    lambda s: s.strip(". ") == s and "/" not in s
)


@settings(FUZZ, max_examples=25)
@given(_NAME, _NAME)
def test_deleting_one_child_never_touches_the_others_files(
    tmp_path_factory: pytest.TempPathFactory, two_children: tuple[Path, Path], a: str, b: str
) -> None:
    import shutil

    from yolo_robot.research.exports import export_logs
    from yolo_robot.research.participants import delete_participant

    if a == b:
        return
    logs = tmp_path_factory.mktemp("children")
    theirs = logs / f"{b}.jsonl"
    shutil.copy(two_children[1], theirs)
    export_logs([theirs], "csv")
    kept = {p: p.read_bytes() for p in logs.rglob("*") if p.is_file()}
    mine = logs / f"{a}.jsonl"
    shutil.copy(two_children[0], mine)
    export_logs([mine], "csv")
    result = delete_participant(logs, "P07")
    assert result.complete and not mine.exists() and not mine.with_suffix(".csv").exists()
    assert {p: p.read_bytes() for p in logs.rglob("*") if p.is_file()} == kept


# -- the hub: each MQTT topic a robot's login may write, and the HTTP API ----------------------
_PAYLOADS = st.one_of(
    st.binary(max_size=200),
    st.recursive(
        st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=20)),
        lambda inner: (
            st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
        ),
        max_leaves=12,
    ).map(lambda v: json.dumps(v).encode()),
    st.builds(
        lambda sid, records: json.dumps({"session_id": sid, "records": records}).encode(),
        st.sampled_from(["s1", "s2", "../x", ""]),
        st.lists(
            st.dictionaries(
                st.sampled_from(["seq", "t", "type", "x"]),
                st.one_of(st.integers(-3, 6), st.text(max_size=3), st.none()),
                max_size=4,
            ),
            max_size=5,
        ),
    ),
)


@settings(FUZZ, max_examples=200)
@given(st.sampled_from(["connection", "info", "state", "log", "cmd/result"]), _PAYLOADS)
def test_every_topic_a_robot_may_write_is_total(tmp: Path, leaf: str, payload: bytes) -> None:
    """Whatever a robot's login publishes on its own topics: no exception in the hub, the
    page can still be given, and no ack ever covers a line the file does not hold."""
    pytest.importorskip("paho.mqtt.client", reason="pip install 'yolo-robot[hub]'")
    from types import SimpleNamespace

    from yolo_robot.hub.broker import HubLogin
    from yolo_robot.hub.collector import Collector

    msg = SimpleNamespace(topic=f"yolo/v1/r1/{leaf}", payload=payload, retain=False)
    c = Collector(tmp / "hub-fuzz", HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    (c._on_cmd_message if leaf == "cmd/result" else c._on_message)(None, None, msg)
    c._sync_logs()  # the collector's tick: sync, then acks
    json.dumps(c.robots_list())
    c.store.close()
    for robot, sessions in c._acks.items():
        for sid, acked in sessions.items():
            path = c.store.path_of(robot, sid)
            assert (
                acked < (path.read_bytes().count(b"\n") if path.exists() else 0) + 0 or acked == -1
            )


_SEGMENT = st.text(alphabet=st.characters(codec="utf-8", exclude_characters="/?#"), max_size=12)


@settings(FUZZ, max_examples=120)
@given(
    st.sampled_from(["GET", "POST"]),
    st.sampled_from(
        [
            "/api/robots/{}/stop",
            "/api/robots/{}/logs",
            "/api/robots/r1/logs/{}.jsonl",
            "/api/groups/{}/stop",
            "/api/commands/{}",
            "/api/robots/r1/{}",
            "/{}",
        ]
    ),
    _SEGMENT,
    st.binary(max_size=300),
)
def test_the_hub_http_api_is_total(
    tmp: Path, method: str, route: str, segment: str, body: bytes
) -> None:
    pytest.importorskip("paho.mqtt.client", reason="pip install 'yolo-robot[hub]'")
    from urllib.parse import quote

    from starlette.testclient import TestClient

    from yolo_robot.hub.app import create_hub_app
    from yolo_robot.hub.broker import HubLogin
    from yolo_robot.hub.collector import Collector

    c = Collector(tmp / "hub-http", HubLogin("mqtt://127.0.0.1:1", "hub", "x"))

    class Sent:  # the command connection, up: what would be published is dropped
        def publish(self, *args: Any) -> None:
            pass

    c._cmd_client = Sent()  # type: ignore[assignment]
    c._cmd_connected.set()
    with TestClient(create_hub_app(c), base_url="http://127.0.0.1:8766") as client:
        r = client.request(method, route.format(quote(segment, safe="")), content=body)
        assert r.status_code < 500, r.text
    c.store.close()


@settings(FUZZ, max_examples=80)
@given(
    st.sampled_from(["GET", "POST", "PUT"]),
    st.sampled_from(
        ["/", "/api/state", "/api/config", "/api/log", "/api/stop", "/static/{}", "/{}"]
    ),
    _SEGMENT,
    st.sampled_from([None, "http://evil.example", "null"]),
    st.booleans(),
)
def test_the_web_http_api_is_total_and_keeps_its_guard(
    panel: Any, method: str, route: str, segment: str, origin: str | None, with_token: bool
) -> None:
    from urllib.parse import quote

    from starlette.testclient import TestClient

    from yolo_robot.web.app import create_app

    url = route.format(quote(segment, safe="")) + ("?token=s3cret" if with_token else "")
    headers = {"origin": origin} if origin else {}
    app = create_app(panel, token="s3cret", allowed_hosts=None)
    with TestClient(app, base_url="http://127.0.0.1") as client:
        r = client.request(method, url, headers=headers)
    assert r.status_code < 500, r.text
    if not with_token or (origin and method != "GET"):
        assert r.status_code in (403, 405), (method, url, origin, r.status_code)
