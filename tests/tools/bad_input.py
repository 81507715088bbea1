"""Feed every reader, command, page and hub hostile input; print how each kind ended.

    PYTHONPATH=src python tests/tools/bad_input.py [--seed 1] [--per-file 12] [--quick]

Mutates the shipped characters, scenarios, robot config example, trace files, the shipped
shape model and session logs made here (numbers too large for a float or over Python's
digit limit, 2000-deep nesting, latin-1, truncation, byte flips, type swaps, control
characters, empty and binary files…), and runs each through the command the user would run
(``check``, ``simulate``, ``shapes classify/evaluate/train``, ``report``, ``replay``,
``export`` to every target) in-process. Beyond files: every option of every command (from
the parser itself) given values no option may take, output paths that are folders, files
or devices, logs that break each rule of docs/log-schema.md, the ``participants`` commands
on two children whose file names overlap, the web panel's HTTP API and WebSocket, and the
hub's HTTP API and each MQTT topic a robot's login may write. Each case ends as one of:

* ``clear error``: refused with a message (exit status 1 or 2, an HTTP 4xx, an error
  reply), no traceback;
* ``accepted``: the input was valid, or it cannot be told from a valid one (a mutation
  that changed a comment), and it was used;
* ``TRACEBACK``: an exception escaped, an HTTP 500 — a bug;
* ``HANG``: it ran longer than its time limit;
* ``SILENT ACCEPT``: an input that must be refused (a rule broken, a value no option
  takes) was taken without a word;
* ``DATA LOST``: another participant's file changed or went, a line was acknowledged that
  is not on disk;
* ``ACCESS GRANTED``: a request without the token, from another origin or another host
  got in.

The script exits 1 if any case ended in one of the capitalised outcomes.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import random
import signal
import sys
import tempfile
import time
from collections import Counter, defaultdict
from collections.abc import Callable, Iterable, Iterator
from importlib import resources
from pathlib import Path
from typing import Any

#: (kind, case name, run → an exit status: 0 accepted, else a clear error; or an outcome)
Case = tuple[str, str, Callable[[], "int | str"]]

ACCEPTED, CLEAR = "accepted", "clear error"
TRACEBACK, HANG = "TRACEBACK", "HANG"
SILENT, LOST, GRANTED = "SILENT ACCEPT", "DATA LOST", "ACCESS GRANTED"
OUTCOMES = (CLEAR, ACCEPTED, TRACEBACK, HANG, SILENT, LOST, GRANTED)


def refused(code: int) -> str:
    """For an input that must be refused: refused, or taken silently."""
    return CLEAR if code != 0 else SILENT


TIME_LIMIT_S = 60


class _Timeout(Exception):
    pass


@contextlib.contextmanager
def _limit(seconds: int) -> Iterator[None]:
    def _alarm(signum: int, frame: Any) -> None:
        raise _Timeout

    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def cli(*argv: str) -> int:
    """``yolo-robot ARGV`` in-process; stdout/stderr captured; SystemExit → its status."""
    code, _, err = cli_output(*argv)
    if code != 0 and not err.strip():
        raise AssertionError(f"exit {code} without a message")
    return code


def cli_output(*argv: str) -> tuple[int, str, str]:
    """``cli``, with what it printed on stdout and stderr."""
    from yolo_robot.apps.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
    if "Traceback" in err.getvalue():
        raise AssertionError("a traceback was printed")
    return code, out.getvalue(), err.getvalue()


def rerun(log: Path) -> int:
    """``replay --rerun``: exit 1 with ``differs:`` lines is its answer (the log was edited)."""
    code, out, err = cli_output("replay", "--rerun", str(log))
    if code != 0 and not err.strip() and "differs: " not in out:
        raise AssertionError(f"exit {code} without a message")
    return code


# -- mutations of text files --------------------------------------------------------------
def mutations(text: str, rng: random.Random, n: int) -> Iterator[tuple[str, bytes]]:
    """Named mutations of a text file: the systematic ones, then ``n`` random ones."""
    data = text.encode("utf-8")
    yield "empty file", b""
    yield "binary file", bytes(rng.randrange(256) for _ in range(512))
    yield "latin-1 text", (text + "\n# Zoë\n").encode("latin-1", "replace")
    yield "UTF-8 with a BOM", b"\xef\xbb\xbf" + data
    yield "truncated in the middle", data[: len(data) // 2]
    yield "2000-deep nesting", data + b"\nzz = " + b"[" * 2000 + b"]" * 2000 + b"\n"
    yield "40-deep nesting", data + b"\nzz = " + b"[" * 40 + b"]" * 40 + b"\n"
    numbers = [i for i, ch in enumerate(text) if ch.isdigit() and not text[i - 1].isalnum()]
    if numbers:
        i = rng.choice(numbers)
        yield "a 400-digit number", (text[:i] + "9" * 400 + text[i:]).encode()
        yield "a 5000-digit number", (text[:i] + "9" * 5000 + text[i:]).encode()
        yield "1e400", (text[:i] + "1e400" + text[i + 1 :]).encode()
        yield "a negative number", (text[:i] + "-" + text[i:]).encode()
    strings = [i for i, ch in enumerate(text) if ch == '"']
    if strings:
        i = rng.choice(strings)
        yield "ANSI escape in a string", (text[: i + 1] + "\\u001b[2J" + text[i + 1 :]).encode()
        yield "newline in a string", (text[: i + 1] + "\\nforged line" + text[i + 1 :]).encode()
    for k in range(n):
        d = bytearray(data)
        how = rng.randrange(4)
        if how == 0 and d:
            for _ in range(rng.randrange(1, 6)):
                d[rng.randrange(len(d))] = rng.randrange(32, 127)
            yield f"random bytes #{k}", bytes(d)
        elif how == 1 and d:
            yield f"cut at a random byte #{k}", bytes(d[: rng.randrange(len(d))])
        elif how == 2:
            lines = text.splitlines()
            if lines:
                del lines[rng.randrange(len(lines))]
            yield f"a line deleted #{k}", "\n".join(lines).encode()
        else:
            lines = text.splitlines()
            swaps = ['"text"', "true", "[]", "{}", "-1", "0", "1e308", "[[1, 2]]"]
            idx = [j for j, line in enumerate(lines) if " = " in line]
            if idx:
                j = rng.choice(idx)
                key = lines[j].split(" = ", 1)[0]
                lines[j] = f"{key} = {rng.choice(swaps)}"
            yield f"a value of another type #{k}", "\n".join(lines).encode()


def write(tmp: Path, name: str, data: bytes) -> Path:
    p = tmp / name
    p.write_bytes(data)
    return p


# -- the cases per input kind -------------------------------------------------------------
def mutated_shipped(
    package: str, folder: str, prefix: str, tmp: Path, rng: random.Random, n: int
) -> Iterator[tuple[str, Path]]:
    """(``file: mutation``, the mutated copy) of each shipped TOML file of ``folder``."""
    shipped = resources.files(package) / folder
    for f in sorted(shipped.iterdir(), key=lambda f: f.name):
        if not f.name.endswith(".toml"):
            continue
        for label, data in mutations(f.read_text(encoding="utf-8"), rng, n):
            yield f"{f.name}: {label}", write(tmp, f"{prefix}{rng.randrange(10**9)}.toml", data)


def character_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    for name, p in mutated_shipped("yolo_robot.characters", "data", "c", tmp, rng, n):
        yield "character file", name, lambda p=p: cli("check", str(p))
    yield "character file", "missing file", lambda: cli("check", str(tmp / "none.toml"))
    yield "character file", "a folder", lambda: cli("check", str(tmp))
    yield "character file", "unknown name", lambda: cli("check", "no-such-one")


def scenario_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    for name, p in mutated_shipped("yolo_robot", "scenarios", "s", tmp, rng, n):
        yield (
            "scenario file",
            name,
            lambda p=p: cli("simulate", "-q", "--seed", "1", "-s", str(p)),
        )
    yield "scenario file", "missing file", lambda: cli("simulate", "-q", "-s", "none.toml")


def config_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    from yolo_robot.body.config import example_toml, load_config
    from yolo_robot.errors import YoloError

    def load(p: Path) -> int:
        try:
            load_config(p)
        except YoloError as exc:
            if not str(exc).startswith(str(p)):
                raise AssertionError(f"the error does not name the file: {exc}") from None
            return 1
        return 0

    for label, data in mutations(example_toml(), rng, 3 * n):
        p = write(tmp, f"r{rng.randrange(10**9)}.toml", data)
        yield "robot config", f"example: {label}", lambda p=p: load(p)
    yield "robot config", "missing file", lambda: load(tmp / "none.toml")


def trace_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    import numpy as np

    from yolo_robot.shapes.datasets import Trace, write_jsonl
    from yolo_robot.vocab import Shape

    good = tmp / "good.jsonl"
    gen = np.random.default_rng(1)
    write_jsonl(
        good,
        [
            Trace(s, np.cumsum(gen.normal(0, 5, (30, 2)), axis=0).round(), f"case:{i}")
            for i, s in enumerate(list(Shape.drawable()) * 2)
        ],
    )
    text = good.read_text()
    original = "[(0, 0), (5, 7), (9, 2), (12, 12), 'spikes']\n[(1, 1), (2, 2), 'straight']\n"
    sources = [("traces.jsonl", text, ".jsonl"), ("original.txt", original, ".txt")]
    for name, content, ext in sources:
        for label, data in mutations(content, rng, n):
            p = write(tmp, f"t{rng.randrange(10**9)}{ext}", data)
            yield (
                "trace file",
                f"{name}: {label} (classify)",
                lambda p=p: cli("shapes", "classify", str(p)),
            )
            yield (
                "trace file",
                f"{name}: {label} (evaluate)",
                lambda p=p: cli("shapes", "evaluate", "--data", str(p)),
            )
    for label, pts in (
        ("strings", '[["a", "b"], [1, 2]]'),
        ("NaN", "[[NaN, 1], [2, 3]]"),
        ("empty list", "[]"),
        ("one point", "[[1, 2]]"),
        ("huge numbers", "[[1e308, 1e308], [-1e308, 1]]"),
    ):
        p = write(tmp, f"p{rng.randrange(10**9)}.json", pts.encode())
        yield (
            "trace file",
            f"points: {label} (classify)",
            lambda p=p: cli("shapes", "classify", str(p)),
        )
    still = write(tmp, "still.jsonl", b'{"label": "spikes", "points": [[0, 0], [0, 0]]}\n' * 3)
    yield (
        "trace file",
        "no motion (train)",
        lambda: cli("shapes", "train", "--data", str(still), "--out", str(tmp / "m.npz")),
    )


def model_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    from yolo_robot.shapes.model import DEFAULT_MODEL

    data = (resources.files("yolo_robot.shapes") / "models" / DEFAULT_MODEL).read_bytes()
    traces = write(tmp, "pts.json", b"[[0, 0], [10, 10], [20, 0], [30, 10], [40, 0]]")
    variants: list[tuple[str, bytes]] = [
        ("empty file", b""),
        ("not a zip", b"hello"),
        ("a character file", b'name = "x"\n'),
    ]
    for k in range(3 * n):
        d = bytearray(data)
        if k % 2:
            variants.append((f"truncated #{k}", bytes(d[: rng.randrange(len(d))])))
        else:
            for _ in range(rng.randrange(1, 20)):
                d[rng.randrange(len(d))] = rng.randrange(256)
            variants.append((f"random bytes #{k}", bytes(d)))
    for label, blob in variants:
        p = write(tmp, f"m{rng.randrange(10**9)}.npz", blob)
        yield (
            "model file",
            label,
            lambda p=p: cli("shapes", "classify", str(traces), "--model", str(p)),
        )
    yield (
        "model file",
        "missing file",
        lambda: cli("shapes", "classify", str(traces), "--model", str(tmp / "none.npz")),
    )


def log_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    log = tmp / "session.jsonl"
    code = cli("simulate", "-q", "--seed", "3", "-s", "taps", "--log", str(log), "--sync")
    if code != 0:
        raise SystemExit("could not make a session log to mutate")
    text = log.read_text()
    lines = text.splitlines()
    commands: list[tuple[str, Callable[[Path], tuple[str, ...]]]] = [
        ("report", lambda p: ("report", str(p), "--out", str(tmp / f"rep{rng.randrange(10**9)}"))),
        ("replay", lambda p: ("replay", "--fast", str(p))),
    ]
    for target in ("elan", "boris", "boris-project", "csv", "bids"):
        commands.append(
            (
                f"export {target}",
                lambda p, target=target: (
                    "export",
                    str(p),
                    "--to",
                    target,
                    "--out",
                    str(tmp / f"x{rng.randrange(10**9)}"),
                ),
            )
        )
    damaged: list[tuple[str, bytes]] = list(mutations(text, rng, n))
    mid = len(lines) // 2

    def with_line(i: int, new: str) -> bytes:
        out = list(lines)
        out[i] = new
        return ("\n".join(out) + "\n").encode()

    def field(i: int, **values: Any) -> bytes:
        r = json.loads(lines[i])
        r.update(values)
        return with_line(i, json.dumps(r))

    damaged += [
        ("one corrupt line in the middle", with_line(mid, lines[mid][: len(lines[mid]) // 2])),
        ("t is a list", field(mid, t=[1])),
        ("t is a string", field(mid, t="1.5")),
        ("t is null", field(mid, t=None)),
        ("t is 1e308", field(mid, t=1e308)),
        ("an event without type", with_line(mid, '{"t": 1.0}')),
        ("a JSON array line", with_line(mid, "[1, 2, 3]")),
        ("a file of JSON arrays", b"[1]\n[2]\n"),
        ("a shape-trace file", b'{"label": "spikes", "points": [[0, 0], [1, 1]]}\n'),
        ("a TOML file", b'name = "x"\n[general]\n'),
        ("cut short (last line)", text.encode()[: len(text.encode()) - 7]),
    ]
    seen: set[str] = set()
    for i, line in enumerate(lines):
        r = json.loads(line)
        if r.get("type") in {"touch_end", "shape", "behavior_start", "sync"} - seen:
            seen.add(r["type"])
            for key in [k for k in r if k not in ("t", "type", "seq", "wall")][:3]:
                r2 = dict(r)
                del r2[key]
                damaged.append((f"{r['type']} without {key}", with_line(i, json.dumps(r2))))
    for label, data in damaged:
        p = write(tmp, f"l{rng.randrange(10**9)}.jsonl", data)
        for cname, argv in commands:
            yield "session log", f"{label} ({cname})", lambda p=p, argv=argv: cli(*argv(p))
    cut = write(tmp, "cut.jsonl", text.encode()[: len(text.encode()) * 2 // 3])
    yield (
        "session log",
        "cut short, --sync-marks (export elan)",
        lambda: cli(
            "export", str(cut), "--to", "elan", "--sync-marks", "1", "30", "--out", str(tmp / "sm")
        ),
    )
    for cname, argv in commands:
        yield (
            "session log",
            f"missing file ({cname})",
            lambda argv=argv: cli(*argv(tmp / "none.jsonl")),
        )


def cli_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    for argv in (
        ("simulate", "--rate", "0"),
        ("simulate", "--rate", "-5"),
        ("simulate", "--rate", "1e9"),
        ("simulate", "--rate", "nan"),
        ("simulate", "--seed", "x"),
        ("simulate", "-c", "no-such-character"),
        ("replay", "--speed", "0", "x.jsonl"),
        ("export", "x.jsonl", "--to", "elan", "--offset", "inf"),
        ("shapes", "train", "--synthetic", "-3"),
        ("sim", "--port", "70000"),
        ("participants", "delete", "P-07", "--logs", str(tmp / "nologs"), "--yes"),
        ("check", "\x1b[2Jname"),
    ):
        yield "command line", " ".join(argv)[:60], lambda argv=argv: cli(*argv)


def web_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    from yolo_robot.errors import YoloError
    from yolo_robot.web.controller import PanelController
    from yolo_robot.web.protocol import SCHEMA, handle, parse_message

    controller = PanelController("exuberant", seed=1)

    def send(raw: str | bytes) -> int:
        try:
            command = parse_message(raw)
        except YoloError:
            return 1
        reply = handle(controller, command)
        return 0 if reply["type"] == "ok" else 1

    values: list[Any] = [None, True, 0, -1, 1e308, 10**400, "", "x" * 200, [], {}, "\ud800"]
    messages: list[tuple[str, str | bytes]] = [
        ("not JSON", "{"),
        ("2000-deep nesting", "[" * 2000 + "]" * 2000),
        ("a 5000-digit number", '{"type": "speed", "value": ' + "9" * 5000 + "}"),
        ("bytes, not UTF-8", b"\xff\xfe{}"),
        ("NaN", '{"type": "move", "dx": NaN, "dy": 0}'),
    ]
    for kind, fields in SCHEMA.items():
        for key in fields:
            for v in values:
                other = {k: 0 for k in fields if k != key}
                raw = json.dumps({"type": kind, key: v, **other}, default=str)
                if v == 10**400:
                    raw = raw.replace('"' + str(v)[:10], str(v)[:10])
                messages.append((f"{kind}.{key} = {str(v)[:20]!r}", raw))
    for k in range(20 * n):
        kind = rng.choice(list(SCHEMA))
        msg = {"type": kind, **{f: rng.choice(values) for f in SCHEMA[kind]}}
        messages.append((f"random {kind} #{k}", json.dumps(msg, default=str)))
    try:
        for label, raw in messages:
            yield "web message", label, lambda raw=raw: send(raw)
    finally:
        controller.shutdown()


# -- every option of every command ----------------------------------------------------------
def _parse_only(parser: argparse.ArgumentParser, argv: list[str]) -> int:
    """Parse ``argv`` with the real parser (no command run): 0, or argparse's status."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            parser.parse_args(argv)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
            if code and not err.getvalue().strip():
                raise AssertionError("refused without a message") from None
            return code
    return 0


def _commands(parser: argparse.ArgumentParser, path: list[str]) -> Iterator[tuple[list[str], Any]]:
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield path, parser
        return
    seen: set[int] = set()
    for a in subs:
        for name, sub in a.choices.items():
            if id(sub) not in seen:
                seen.add(id(sub))
                yield from _commands(sub, [*path, name])


def _base(parser: argparse.ArgumentParser) -> list[str]:
    """The command's required arguments, filled in (so only the option under test fails)."""
    out: list[str] = []
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction | argparse._HelpAction):
            continue
        if not a.option_strings and a.nargs not in ("?", "*"):
            out += ["x"] * (a.nargs if isinstance(a.nargs, int) else 1)
        elif a.option_strings and a.required:
            first = next(iter(a.choices)) if a.choices else "1"
            out += [a.option_strings[-1], str(first)]
    return out


def _numeric(kind: Any) -> bool:
    if kind is None or kind in (str, Path):
        return False
    try:
        kind("1")
    except Exception:  # noqa: BLE001 - any refusal of "1": not a number option
        return False
    try:
        kind("x")
    except Exception:  # noqa: BLE001
        return True
    return False


#: No number option may take these (``nan`` would compare false with every bound).
NOT_NUMBERS = ("nan", "inf", "-inf", "1e400", "9" * 5000, "x", "")
MAYBE_NUMBERS = ("-1", "0", "1e-300", "1e300", "-1e300")
ODD_TEXT = ("\x1b[2J", "x" * 300, "", "../../etc/passwd", "a\nb")


def options_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    from yolo_robot.apps.cli import build_parser

    parser = build_parser()
    for path, sub in _commands(parser, []):
        base = _base(sub)
        cmd = " ".join(path)
        if _parse_only(parser, [*path, *base]) != 0:
            yield "command option", f"{cmd} (its required arguments)", lambda: CLEAR
            continue
        for a in sub._actions:
            if not a.option_strings or a.nargs == 0 or isinstance(a, argparse._HelpAction):
                continue
            opt = a.option_strings[-1]
            count = a.nargs if isinstance(a.nargs, int) else 1
            if a.choices is not None:
                values = [(v, True) for v in ("not-a-choice", "")]
            elif _numeric(a.type):
                values = [(v, True) for v in NOT_NUMBERS] + [(v, False) for v in MAYBE_NUMBERS]
            else:
                values = [(v, False) for v in ODD_TEXT]
            for value, must in values:
                argv = [*path, *base, opt, *[value] * count]

                def run(argv: list[str] = argv, must: bool = must) -> int | str:
                    code = _parse_only(parser, argv)
                    return refused(code) if must else code

                yield "command option", f"{cmd} {opt} {value[:20]!r}", run


# -- output paths and hostile names -----------------------------------------------------------
def paths_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    log = tmp / "paths.jsonl"
    if cli("simulate", "-q", "--seed", "2", "-s", "taps", "--log", str(log)) != 0:
        raise SystemExit("could not make a session log")
    folder = tmp / "a-folder"
    folder.mkdir()
    file = tmp / "a-file.txt"
    file.write_text("mine\n", encoding="utf-8")
    binary = write(tmp, "login.toml", bytes(range(256)) * 4)
    places = {"an existing file": file, "a folder": folder, "/dev/full": Path("/dev/full")}
    commands: dict[str, Callable[[Path], tuple[str, ...]]] = {
        "report --out": lambda p: ("report", str(log), "--out", str(p)),
        "export csv --out": lambda p: ("export", str(log), "--to", "csv", "--out", str(p)),
        "export bids --out": lambda p: ("export", str(log), "--to", "bids", "--out", str(p)),
        "simulate --log-dir": lambda p: ("simulate", "-q", "--seed", "1", "--log-dir", str(p)),
        "shapes train --out": lambda p: ("shapes", "train", "--synthetic", "1", "--out", str(p)),
    }
    wrong = {  # the places each command must refuse
        "report --out": ("an existing file", "/dev/full"),
        "export csv --out": ("an existing file", "/dev/full"),
        "export bids --out": ("an existing file", "/dev/full"),
        "simulate --log-dir": ("an existing file", "/dev/full"),
        "shapes train --out": ("an existing file", "a folder", "/dev/full"),
    }
    for cname, argv in commands.items():
        for pname in wrong[cname]:
            place = places[pname]

            def run(argv: Callable[[Path], tuple[str, ...]] = argv, place: Path = place) -> str:
                before = file.read_bytes()
                outcome = refused(cli(*argv(place)))
                return LOST if file.read_bytes() != before else outcome

            yield "output path", f"{cname} {pname}", run
    more: list[tuple[str, tuple[str, ...]]] = [
        ("simulate --log a folder", ("simulate", "-q", "--log", str(folder))),
        ("simulate --log /dev/full", ("simulate", "-q", "--log", "/dev/full")),
        (
            "export elan --video a folder",
            ("export", str(log), "--to", "elan", "--video", str(folder)),
        ),
        (
            "export csv --combined --out /dev/full",
            ("export", str(log), "--to", "csv", "--combined", "--out", "/dev/full"),
        ),
        ("a 300-character character name", ("simulate", "-q", "-c", "x" * 300)),
        ("a 300-character scenario name", ("simulate", "-q", "-s", "x" * 300)),
        ("a 300-character log name", ("report", "x" * 300 + ".jsonl")),
        ("a binary --hub-credentials", ("run", "--body", "sim", "--hub-credentials", str(binary))),
        (
            "a folder as --hub-credentials",
            ("run", "--body", "sim", "--hub-credentials", str(folder)),
        ),
        ("--hub-group 'bad/+#'", ("run", "--body", "sim", "--hub-group", "bad/+#")),
        ("a 300-character participant", ("simulate", "-q", "--participant", "P" + "7" * 300)),
        ("a participant with a newline", ("simulate", "-q", "--participant", "P07\nP08")),
        ("replay --speed 1e-300", ("replay", str(log), "--speed", "1e-300")),
        (
            "export --sync-marks -5 -1",
            ("export", str(log), "--to", "csv", "--sync-marks", "-5", "-1"),
        ),
        ("simulate --rate 1e-300", ("simulate", "-q", "--rate", "1e-300")),
    ]
    for label, argv2 in more:
        yield "output path", label, lambda argv2=argv2: refused(cli(*argv2))
    long_story = write(
        tmp,
        "long-story.toml",
        b'name = "Long"\n'
        + b"".join(
            b"[creativity.%s]\nminutes = 1440.0\n" % p
            for p in (b"rising_action", b"climax", b"falling_action")
        ),
    )
    yield "output path", "a 72-hour story (check)", lambda: refused(cli("check", str(long_story)))
    yield (
        "output path",
        "a 72-hour story (simulate)",
        lambda: refused(cli("simulate", "-q", "-c", str(long_story))),
    )

    kept = tmp / "eof" / "p07.jsonl"
    cli("simulate", "-q", "--seed", "2", "-s", "taps", "--participant", "P07", "--log", str(kept))

    def at_eof() -> str:
        old = sys.stdin
        sys.stdin = io.StringIO("")
        try:
            code = cli("participants", "delete", "P07", "--logs", str(kept.parent))
        finally:
            sys.stdin = old
        return CLEAR if code != 0 and kept.exists() else LOST

    yield "output path", "end of input at the y/N question", at_eof


# -- session logs that break a rule of docs/log-schema.md -------------------------------------
def schema_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    log = tmp / "rules.jsonl"
    code = cli("simulate", "-q", "--seed", "5", "-s", "football", "--log", str(log))
    if code != 0:
        raise SystemExit("could not make a session log")
    good = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]

    def first(**match: Any) -> int:
        return next(i for i, r in enumerate(good) if all(r.get(k) == v for k, v in match.items()))

    touch, drive = first(type="path", source="touch"), first(type="path", source="drive")
    rules: list[tuple[str, Callable[[list[dict[str, Any]]], None]]] = [
        ("no session_start", lambda ls: ls.pop(0)),
        ("two session_starts", lambda ls: ls.insert(3, dict(ls[0]))),
        ("a repeated seq", lambda ls: ls[5].update(seq=ls[4]["seq"])),
        ("a seq going back", lambda ls: ls[5].update(seq=1)),
        ('schema_version "two"', lambda ls: ls[0].update(schema_version="two")),
        ("schema_version 99", lambda ls: ls[0].update(schema_version=99)),
        ("path dx shorter than dt", lambda ls: ls[touch].update(dx=ls[touch]["dx"][:-1])),
        ("path dt holds 1e308", lambda ls: ls[touch]["dt"].__setitem__(0, 1e308)),
        ("path dy holds a string", lambda ls: ls[touch]["dy"].__setitem__(0, "3")),
        ("path wheels of 2", lambda ls: ls[drive]["wheels"].__setitem__(0, [1, 2])),
        ("header rate 1e9", lambda ls: ls[0].update(rate=1e9)),
        ("header rate 1e-300", lambda ls: ls[0].update(rate=1e-300)),
        ('header seed "x"', lambda ls: ls[0].update(seed="x")),
        ("header seed 10**30", lambda ls: ls[0].update(seed=10**30)),
        ("header max_seconds -1", lambda ls: ls[0].update(max_seconds=-1)),
        ("header sync_flashes of 1e300", lambda ls: ls[0].update(sync_flashes=[[0, 1e300]])),
        ("header recognition guess", lambda ls: ls[0].update(recognition="guess")),
        ("header shapes_model a string", lambda ls: ls[0].update(shapes_model="x")),
        (
            "a 72-hour story in the header",
            lambda ls: ls[0].update(
                character_toml=ls[0]["character_toml"].replace("minutes = ", "minutes = 1440 #")
            ),
        ),
        ("touch_end duration -1", lambda ls: ls[first(type="touch_end")].update(duration=-1)),
    ]
    commands: list[tuple[str, Callable[[Path], tuple[str, ...]]]] = [
        ("report", lambda p: ("report", str(p), "--out", str(tmp / f"rr{rng.randrange(10**9)}"))),
        ("replay", lambda p: ("replay", "--fast", str(p))),
        ("rerun", lambda p: ("replay", "--rerun", str(p))),
        ("export csv", lambda p: ("export", str(p), "--to", "csv", "--out", str(tmp / "xr"))),
        ("export elan", lambda p: ("export", str(p), "--to", "elan", "--out", str(tmp / "xr"))),
        ("shapes --from-log", lambda p: ("shapes", "classify", str(p), "--from-log")),
    ]
    # Every header field a re-run reads, edited: each value refused or re-run, never a crash.
    rerun_keys = (
        "seed",
        "rate",
        "max_seconds",
        "sync_flashes",
        "shapes_model",
        "recognition",
        "character_toml",
        "character_sha256",
        "scenario_toml",
        "scenario_sha256",
        "body",
        "clock",
        "versions",
        "session_id",
        "scenario_source",
        "character_source",
    )
    odd: list[Any] = [
        None,
        True,
        -1,
        0,
        1e308,
        10**30,
        "",
        "x",
        [],
        {},
        [[1]],
        [[0, 1e9]],
        {"sha256": 5, "allowed": "abc", "name": {"a": 1}},
        {"class": 3},
    ]
    for key in rerun_keys:
        for value in odd[: 6 + n]:
            head = dict(good[0], **{key: value})
            data = "".join(json.dumps(r) + "\n" for r in [head, *good[1:]]).encode()
            p = write(tmp, f"head{rng.randrange(10**9)}.jsonl", data)
            yield (
                "log rule",
                f"header {key} = {str(value)[:16]} (rerun)",
                lambda p=p: rerun(p),
            )
    for label, breaks in rules:
        lines = json.loads(json.dumps(good))
        breaks(lines)
        data = "".join(json.dumps(r) + "\n" for r in lines).encode()
        p = write(tmp, f"rule{rng.randrange(10**9)}.jsonl", data)
        for cname, argv in commands:
            if label.startswith(("header shapes_model", "a 72-hour")) and cname != "rerun":
                continue  # only the re-run reads these
            yield "log rule", f"{label} ({cname})", lambda p=p, argv=argv: refused(cli(*argv(p)))


# -- the participants commands, two children whose names overlap -------------------------------
def participants_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    import hashlib
    import shutil

    made: dict[str, Path] = {}

    def made_log(pid: str) -> Path:
        """One real session log per code (copied into each case's folder)."""
        if pid not in made:
            p = tmp / "pp-src" / f"{pid}.jsonl"
            seed = str(len(made) + 1)
            argv = ("simulate", "-q", "--seed", seed, "-s", "taps", "--participant", pid)
            if cli(*argv, "--log", str(p)) != 0:
                raise SystemExit("could not make a participant's log")
            made[pid] = p
        return made[pid]

    def digest(files: Iterable[Path]) -> dict[Path, str]:
        return {f: hashlib.sha256(f.read_bytes()).hexdigest() for f in files if f.is_file()}

    def setup(
        mine: str, theirs: str, other: str = "P08", exports: tuple[str, ...] = ("csv",)
    ) -> tuple[Path, Path, Path, list[str], set[Path]]:
        """Two children's logs and exports; also the set of files made for P07."""
        root = tmp / f"pp{rng.randrange(10**9)}"
        logs, videos = root / "logs", root / "videos"
        logs.mkdir(parents=True)
        videos.mkdir()
        a, b = logs / mine, logs / theirs
        shutil.copy(made_log(other), b)
        for log in (b,):
            for to in exports:
                cli("export", str(log), "--to", to, "--out", str(videos if to == "elan" else logs))
        before = set(root.rglob("*"))
        shutil.copy(made_log("P07"), a)
        for to in exports:
            cli("export", str(a), "--to", to, "--out", str(videos if to == "elan" else logs))
        return root, a, b, ["--also", str(videos)], set(root.rglob("*")) - before

    def judge(mine: set[Path], root: Path, argv: list[str], rewritten: set[Path] = set()) -> str:  # noqa: B006
        """LOST if any file not made for P07 changed or went; SILENT if P07's stayed."""
        others = digest(set(root.rglob("*")) - mine - rewritten)
        code = cli(*argv)
        changed = digest(others)
        if changed != others:
            gone = sorted(str(p) for p in others if changed.get(p) != others[p])
            print(f"changed or gone: {gone}", file=sys.stderr)
            return LOST
        if code != 0:
            return CLEAR
        return SILENT if any(p.exists() for p in mine) else ACCEPTED

    plain = [
        ("day1.jsonl vs day1.p08.jsonl", "day1.jsonl", "day1.p08.jsonl", "P08", ("csv", "boris")),
        ("s1.jsonl vs s1.v2.jsonl, --also videos", "s1.jsonl", "s1.v2.jsonl", "P08", ("elan",)),
        ("s[0-9].jsonl vs s1.jsonl", "s[0-9].jsonl", "s1.jsonl", "P08", ("csv",)),
        ("*.jsonl vs a.jsonl", "*.jsonl", "a.jsonl", "P08", ("csv",)),
        ("?.jsonl vs b.jsonl", "?.jsonl", "b.jsonl", "P08", ("csv",)),
        ("look-alike codes P07 / P070", "P07.jsonl", "P070.jsonl", "P070", ("csv", "elan")),
        ("P07's log named like P08's", "P08.jsonl", "P07.jsonl", "P08", ("csv",)),
        ("names with spaces", "day 1.jsonl", "day 1 (2).jsonl", "P08", ("csv",)),
    ]
    for label, mine, theirs, other, exports in plain:

        def run(
            mine: str = mine, theirs: str = theirs, other: str = other, exports: Any = exports
        ) -> str:
            root, _, _, also, made_for_p07 = setup(mine, theirs, other, exports)
            argv = ["participants", "delete", "P07", "--logs", str(root / "logs"), *also, "--yes"]
            return judge(made_for_p07, root, argv)

        yield "participants", f"delete: {label}", run

    def replaced() -> str:
        root, a, b, also, _made_for_p07 = setup("a.jsonl", "b.jsonl", "P08", ())
        video = root / "videos" / "clip.mp4"
        video.write_bytes(b"")
        cli("export", str(a), "--to", "elan", "--video", str(video))
        cli("export", str(b), "--to", "elan", "--video", str(video), "--force")
        argv = ["participants", "delete", "P07", "--logs", str(root / "logs"), *also, "--yes"]
        # clip.eaf now holds P08's session: it must stay; P07's log and record go
        return judge({a, a.with_suffix(".exports")}, root, argv)

    yield "participants", "delete: an ELAN file exported again for P08 (--force)", replaced

    def record_names_other() -> str:
        root, a, b, _, made_for_p07 = setup("a.jsonl", "b.jsonl", "P08", ("csv",))
        with a.with_suffix(".exports").open("a", encoding="utf-8") as f:
            for path in (b, b.with_suffix(".csv")):
                f.write(json.dumps({"kind": "csv", "path": str(path)}) + "\n")
        argv = ["participants", "delete", "P07", "--logs", str(root / "logs"), "--yes"]
        return judge(made_for_p07, root, argv)

    yield "participants", "delete: P07's export record names P08's files", record_names_other

    def combined() -> str:
        root, a, b, _, made_for_p07 = setup("a.jsonl", "b.jsonl", "P08", ())
        both = root / "both.csv"
        cli("export", str(a), str(b), "--to", "csv", "--combined", "--out", str(both))
        before = set(root.rglob("*"))
        cli("export", str(a), str(b), "--to", "bids", "--out", str(root / "bids"))
        p07_bids = {p for p in set(root.rglob("*")) - before if "sub-P07" in str(p)}
        argv = ["participants", "delete", "P07", "--logs", str(root), "--yes"]
        table = root / "bids" / "participants.tsv"  # rewritten without P07's row, by design
        mine = made_for_p07 | p07_bids | {a.with_suffix(".exports")}
        outcome = judge(mine, root, argv, {table})
        # the first column: participants.tsv also holds age, assent and consent columns
        rows = [r.split("\t")[0] for r in table.read_text(encoding="utf-8").splitlines()]
        return outcome if rows == ["participant_id", "sub-P08"] else LOST

    yield "participants", "delete: a table and a BIDS dataset of both children", combined

    def dry_run() -> str:
        root, *_ = setup("a.jsonl", "b.jsonl", "P08", ("csv",))
        keep = digest(p for p in root.rglob("*"))
        code = cli("participants", "delete", "P07", "--logs", str(root), "--dry-run")
        return LOST if digest(keep) != keep else (ACCEPTED if code == 0 else CLEAR)

    yield "participants", "delete --dry-run deletes nothing", dry_run
    for code in ("", "../P08", "P*", "P0?", "[P]07", "\x1b[2J", "x" * 300):

        def odd(code: str = code) -> str:
            root, *_ = setup("a.jsonl", "b.jsonl", "P08", ("csv",))
            keep = digest(p for p in root.rglob("*"))
            argv = ["participants", "delete", code, "--logs", str(root), "--yes"]
            got = cli(*argv)
            return LOST if digest(keep) != keep else (ACCEPTED if got == 0 else CLEAR)

        yield "participants", f"delete {code[:20]!r}: nobody's code", odd
    yield "participants", "list", lambda: cli("participants", "list", "--logs", str(tmp))


# -- the web panel: HTTP API and WebSocket --------------------------------------------------------
def http_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    from starlette.testclient import TestClient

    from yolo_robot.web.app import create_app
    from yolo_robot.web.controller import PanelController
    from yolo_robot.web.protocol import SCHEMA

    controller = PanelController("exuberant", seed=1)
    token = "t0ken-for-the-hostile-run"
    app = create_app(controller, token=token, allowed_hosts=None)
    open_app = create_app(controller)  # loopback, no token: what `yolo-robot sim` serves
    base = "http://127.0.0.1"
    routes = [
        ("GET", "/"),
        ("GET", "/api/state"),
        ("GET", "/api/config"),
        ("GET", "/api/log"),
        ("POST", "/api/stop"),
    ]
    try:
        with TestClient(app, base_url=base) as client, TestClient(open_app, base_url=base) as local:

            def status(c: Any, method: str, url: str, **kw: Any) -> int:
                return int(c.request(method, url, **kw).status_code)

            def must_refuse(code: int) -> str:
                if code >= 500:
                    return TRACEBACK
                return CLEAR if code >= 400 else GRANTED

            for method, url in routes:
                yield (
                    "web HTTP",
                    f"{method} {url} without the token",
                    lambda m=method, u=url: must_refuse(status(client, m, u)),
                )
                yield (
                    "web HTTP",
                    f"{method} {url} with a wrong token",
                    lambda m=method, u=url: must_refuse(status(client, m, u + "?token=nope")),
                )
                yield (
                    "web HTTP",
                    f"{method} {url} from a rebinding Host",
                    lambda m=method, u=url: must_refuse(
                        status(local, m, u, headers={"host": "evil.example"})
                    ),
                )
            yield (
                "web HTTP",
                "POST /api/stop from another origin",
                lambda: must_refuse(
                    status(local, "POST", "/api/stop", headers={"origin": "http://evil.example"})
                ),
            )
            for url in (
                "/api/log?since=abc",
                "/api/log?since=-1",
                "/api/log?since=" + "9" * 5000,
                "/api/state?x=" + "%00" * 100,
                "/static/../../etc/passwd",
                "/static/%2e%2e/%2e%2e/etc/passwd",
                "/api/nope",
                "/" + "a" * 5000,
            ):

                def get(url: str = url) -> str:
                    code = status(local, "GET", url)
                    return TRACEBACK if code >= 500 else (ACCEPTED if code < 400 else CLEAR)

                yield "web HTTP", f"GET {url[:40]}", get

            def ws_refused(headers: dict[str, str], c: Any = local) -> str:
                from starlette.websockets import WebSocketDisconnect

                try:
                    with c.websocket_connect("ws://127.0.0.1/ws", headers=headers) as ws:
                        ws.receive_text()
                except WebSocketDisconnect:
                    return CLEAR
                return GRANTED

            yield (
                "web WebSocket",
                "from another origin",
                lambda: ws_refused({"origin": "http://evil.example"}),
            )
            yield "web WebSocket", "without the token", lambda: ws_refused({}, client)
            values: list[Any] = [None, True, -1, 1e308, 10**30, "", "x" * 300, [], {}, "\ud800"]
            messages: list[tuple[str, str | bytes]] = [
                ("not JSON", "{"),
                ("2000-deep", "[" * 2000 + "]" * 2000),
                ("bytes, not UTF-8", b"\xff\xfe{}"),
                ("NaN", '{"type": "move", "dx": NaN, "dy": 0}'),
                ("huge", '{"type": "ping", "x": "' + "x" * 300_000 + '"}'),
            ]
            for kind, fields in SCHEMA.items():
                for key in fields:
                    for v in values[: 4 + n]:
                        messages.append(
                            (
                                f"{kind}.{key} = {str(v)[:12]!r}",
                                json.dumps({"type": kind, key: v}, default=str),
                            )
                        )
            with local.websocket_connect("ws://127.0.0.1/ws") as ws:

                def send(raw: str | bytes) -> str:
                    if isinstance(raw, bytes):
                        ws.send_bytes(raw)
                    else:
                        ws.send_text(raw)
                    for _ in range(1000):  # state frames come in between
                        msg = json.loads(ws.receive_text())
                        if msg.get("type") == "error":
                            return CLEAR
                        if msg.get("type") == "ok":
                            return ACCEPTED
                    raise AssertionError("no reply")

                for label, raw in messages:
                    yield "web WebSocket", label, lambda raw=raw: send(raw)
                ws.send_text('{"type": "stop"}')
    finally:
        controller.shutdown()


# -- the hub: HTTP API and each MQTT topic a robot's login may write ------------------------------
def hub_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    from starlette.testclient import TestClient

    from yolo_robot.hub.app import create_hub_app
    from yolo_robot.hub.broker import HubLogin
    from yolo_robot.hub.collector import Collector, CommandRecord

    c = Collector(tmp / "hub", HubLogin("mqtt://127.0.0.1:1", "hub", "x"))
    sent: list[str] = []

    class Client:  # the command connection, up, recording what it would publish
        def publish(self, topic: str, payload: bytes, qos: int, retain: bool, props: Any) -> None:
            sent.append(topic)

    c._cmd_client = Client()  # type: ignore[assignment]
    c._cmd_connected.set()

    class Msg:
        def __init__(self, topic: str, payload: bytes) -> None:
            self.topic, self.payload, self.retain = topic, payload, False

    def acks_hold() -> str:
        """No ack past what is on disk: each session's file has every acked line."""
        c._sync_logs()  # the collector's tick: sync, then acks
        for robot, sessions in c._acks.items():
            for sid, acked in sessions.items():
                path = c.store.path_of(robot, sid)
                lines = path.read_bytes().count(b"\n") if path.exists() else 0
                if acked >= lines:
                    return LOST
        json.dumps(c.robots_list())  # the page can still be given
        return ACCEPTED

    payloads: list[tuple[str, bytes]] = [
        ("empty", b""),
        ("not JSON", b"{"),
        ("binary", bytes(range(256))),
        ("2000-deep", b"[" * 2000 + b"]" * 2000),
        ("a list", b"[1, 2]"),
        ("NaN", b'{"x": NaN}'),
        ("a lone surrogate", b'{"status": "\\ud800", "character": "\\ud800"}'),
        ("huge strings", json.dumps({"status": "x" * 100_000, "color": "x" * 1000}).encode()),
        ("wrong types", b'{"status": 7, "groups": "abc", "characters": {"a": 1}, "light": []}'),
    ]
    topics = ("connection", "info", "state", "log", "cmd/result")
    for leaf in topics:
        for label, payload in payloads:

            def feed(leaf: str = leaf, payload: bytes = payload) -> str:
                msg = Msg(f"yolo/v1/r1/{leaf}", payload)
                (c._on_cmd_message if leaf == "cmd/result" else c._on_message)(None, None, msg)
                return acks_hold()

            yield "hub MQTT", f"r1/{leaf}: {label}", feed
    logs: list[tuple[str, Any]] = [
        (
            "records with a lone surrogate",
            [{"seq": 0, "t": 0, "type": "x", "s": "\ud800"}, {"seq": 1, "t": 0, "type": "y"}],
        ),
        ("seq as a string", [{"seq": "0", "t": 0}]),
        ("seq negative / bool / huge", [{"seq": -1}, {"seq": True}, {"seq": 10**30}]),
        ("a gap", [{"seq": 5, "t": 0}]),
        ("a session id with a slash", "../../etc"),
        ("records not a list", {"a": 1}),
    ]
    for label, records in logs:

        def feed_log(records: Any = records, label: str = label) -> str:
            sid = records if isinstance(records, str) else f"s{rng.randrange(10**6)}"
            body = {"session_id": sid, "records": records if not isinstance(records, str) else []}
            c._on_message(None, None, Msg("yolo/v1/r1/log", json.dumps(body).encode()))
            return acks_hold()

        yield "hub MQTT", f"r1/log: {label}", feed_log

    def foreign_result() -> str:
        c.commands["abc123"] = record = CommandRecord("abc123", "stop", 0.0, ("r1",))
        c._on_cmd_message(
            None, None, Msg("yolo/v1/r2/cmd/result", b'{"cmd_id": "abc123", "ok": true}')
        )
        return SILENT if "r2" in record.results else CLEAR

    yield "hub MQTT", "r2 answers a command sent to r1", foreign_result
    app = create_hub_app(c, token="hub-t0ken", allowed_hosts=None)
    base = "http://127.0.0.1:8766"
    with (
        TestClient(app, base_url=base) as client,
        TestClient(create_hub_app(c), base_url=base) as local,
    ):

        def must_refuse(code: int) -> str:
            return TRACEBACK if code >= 500 else (CLEAR if code >= 400 else GRANTED)

        routes = [
            ("GET", "/"),
            ("GET", "/api/robots"),
            ("POST", "/api/stop-all"),
            ("GET", "/api/robots/r1/logs"),
            ("POST", "/api/robots/r1/stop"),
            ("POST", "/api/groups/g1/stop"),
            ("GET", "/api/commands/abc"),
        ]
        for method, url in routes:
            yield (
                "hub HTTP",
                f"{method} {url} without the token",
                lambda m=method, u=url: must_refuse(client.request(m, u).status_code),
            )
            yield (
                "hub HTTP",
                f"{method} {url} from a rebinding Host",
                lambda m=method, u=url: must_refuse(
                    local.request(m, u, headers={"host": "evil.example"}).status_code
                ),
            )
            if method == "POST":
                yield (
                    "hub HTTP",
                    f"{method} {url} from another origin",
                    lambda m=method, u=url: must_refuse(
                        local.request(m, u, headers={"origin": "http://evil.example"}).status_code
                    ),
                )
        hostile = [
            ("POST", "/api/robots/r1/start?wait=nan", None),
            ("POST", "/api/robots/r1/start?wait=1e400", None),
            ("POST", "/api/robots/r1/character", b"\xff\xfe"),
            ("POST", "/api/robots/r1/character", b'{"character": "x\\ud800"}'),
            ("POST", "/api/robots/r1/character", b"[" * 3000),
            ("POST", "/api/robots/..%2F..%2Fetc/stop", None),
            ("POST", "/api/robots/" + "a" * 5000 + "/stop", None),
            ("POST", "/api/groups/bad%2F%2B%23/stop", None),
            ("GET", "/api/robots/r1/logs/..%2F..%2Fhub-login.jsonl", None),
            ("GET", "/api/robots/r1/logs/x%00.jsonl", None),
            ("GET", "/api/commands/" + "x" * 5000, None),
            ("POST", "/api/robots/r1/fly", None),
        ]
        for method, url, body in hostile:

            def req(method: str = method, url: str = url, body: bytes | None = body) -> str:
                code = local.request(method, url, content=body).status_code
                return TRACEBACK if code >= 500 else (ACCEPTED if code < 400 else CLEAR)

            yield "hub HTTP", f"{method} {url[:50]}", req
    c.store.close()


KINDS = (
    options_cases,
    paths_cases,
    schema_cases,
    character_cases,
    scenario_cases,
    config_cases,
    trace_cases,
    model_cases,
    log_cases,
    web_cases,
    cli_cases,
    participants_cases,
    http_cases,
    hub_cases,
)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--per-file", type=int, default=12, help="random mutations per file")
    ap.add_argument("--quick", action="store_true", help="3 random mutations per file")
    ap.add_argument("--verbose", "-v", action="store_true", help="print every case")
    ap.add_argument(
        "--kinds",
        default="",
        help="comma-separated subset: "
        + ",".join(k.__name__.removesuffix("_cases") for k in KINDS),
    )
    args = ap.parse_args()
    n = 3 if args.quick else args.per_file
    rng = random.Random(args.seed)
    table: dict[str, Counter[str]] = defaultdict(Counter)
    bad: list[str] = []
    start = time.monotonic()
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        chosen = [k for k in args.kinds.split(",") if k]
        for make in KINDS:
            if chosen and make.__name__.removesuffix("_cases") not in chosen:
                continue
            for kind, name, run in make(tmp, rng, n):
                try:
                    with _limit(TIME_LIMIT_S):
                        result = run()
                    if isinstance(result, str):
                        outcome = result
                    else:
                        outcome = ACCEPTED if result == 0 else CLEAR
                except _Timeout:
                    outcome = HANG
                    bad.append(f"{kind}: {name}: ran over {TIME_LIMIT_S} s")
                except BaseException as exc:  # noqa: BLE001 - what this script looks for
                    outcome = TRACEBACK
                    bad.append(f"{kind}: {name}: {type(exc).__name__}: {str(exc)[:200]}")
                else:
                    if outcome not in (ACCEPTED, CLEAR):
                        bad.append(f"{kind}: {name}: {outcome}")
                table[kind][outcome] += 1
                if args.verbose:
                    print(f"{kind:15} {outcome:14} {name}", file=sys.stderr, flush=True)
    print("| input kind | cases | " + " | ".join(OUTCOMES) + " |")
    print("|---|---:|" + "---:|" * len(OUTCOMES))
    for kind, counts in table.items():
        total = sum(counts.values())
        print(f"| {kind} | {total} | " + " | ".join(str(counts[o]) for o in OUTCOMES) + " |")
    totals = Counter[str]()
    for counts in table.values():
        totals.update(counts)
    print(
        f"| **all** | {sum(totals.values())} | "
        + " | ".join(str(totals[o]) for o in OUTCOMES)
        + " |"
    )
    print(f"\n{sum(totals.values())} cases in {time.monotonic() - start:.0f} s")
    for line in bad:
        print("  " + line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
