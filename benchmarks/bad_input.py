"""Feed every reader mutated and hostile input; print input kind → cases → outcome.

    PYTHONPATH=src python benchmarks/bad_input.py [--seed 1] [--per-file 12] [--quick]

Mutates the shipped characters, scenarios, robot config example, trace files, the shipped
shape model and session logs made here (numbers too large for a float or over Python's
digit limit, 2000-deep nesting, latin-1, truncation, byte flips, type swaps, control
characters, empty and binary files…), and runs each through the command the user would run
(``check``, ``simulate``, ``shapes classify/evaluate/train``, ``report``, ``replay``,
``export`` to every target) in-process, plus hostile web messages through the panel's
parser and handler. Each case ends as one of:

* ``clear error``: exit status 1 or 2 with a message on stderr, no traceback;
* ``accepted``: exit status 0 (the mutation left a valid input, e.g. a changed comment);
* ``TRACEBACK``: an exception escaped — a bug; the case is printed.

The script exits 1 if any case ended in a traceback or ran longer than its time limit.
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
from collections.abc import Callable, Iterator
from importlib import resources
from pathlib import Path
from typing import Any

Case = tuple[str, str, Callable[[], int]]  # (kind, case name, run → exit status)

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
    from yolo_robot.apps.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
    if code != 0 and not err.getvalue().strip():
        raise AssertionError(f"exit {code} without a message")
    if "Traceback" in err.getvalue():
        raise AssertionError("a traceback was printed")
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
def character_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    folder = resources.files("yolo_robot.characters") / "data"
    for f in sorted(folder.iterdir(), key=lambda f: f.name):
        if not f.name.endswith(".toml"):
            continue
        for label, data in mutations(f.read_text(encoding="utf-8"), rng, n):
            p = write(tmp, f"c{rng.randrange(10**9)}.toml", data)
            yield "character file", f"{f.name}: {label}", lambda p=p: cli("check", str(p))
    yield "character file", "missing file", lambda: cli("check", str(tmp / "none.toml"))
    yield "character file", "a folder", lambda: cli("check", str(tmp))
    yield "character file", "unknown name", lambda: cli("check", "no-such-one")


def scenario_cases(tmp: Path, rng: random.Random, n: int) -> Iterator[Case]:
    folder = resources.files("yolo_robot") / "scenarios"
    for f in sorted(folder.iterdir(), key=lambda f: f.name):
        if not f.name.endswith(".toml"):
            continue
        for label, data in mutations(f.read_text(encoding="utf-8"), rng, n):
            p = write(tmp, f"s{rng.randrange(10**9)}.toml", data)
            yield (
                "scenario file",
                f"{f.name}: {label}",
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


KINDS = (
    character_cases,
    scenario_cases,
    config_cases,
    trace_cases,
    model_cases,
    log_cases,
    web_cases,
    cli_cases,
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
        help="comma-separated subset: character,scenario,config,trace,model,log,web,cli",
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
                        code = run()
                    outcome = "accepted" if code == 0 else "clear error"
                except _Timeout:
                    outcome = "TIMEOUT"
                except BaseException as exc:  # noqa: BLE001 - what this script looks for
                    outcome = "TRACEBACK"
                    bad.append(f"{kind}: {name}: {type(exc).__name__}: {str(exc)[:200]}")
                if outcome == "TIMEOUT":
                    bad.append(f"{kind}: {name}: ran over {TIME_LIMIT_S} s")
                table[kind][outcome] += 1
                if args.verbose:
                    print(f"{kind:15} {outcome:12} {name}", file=sys.stderr, flush=True)
    print("| input kind | cases tried | clear error | accepted | traceback / hang |")
    print("|---|---:|---:|---:|---:|")
    for kind, counts in table.items():
        total = sum(counts.values())
        worst = counts["TRACEBACK"] + counts["TIMEOUT"]
        print(f"| {kind} | {total} | {counts['clear error']} | {counts['accepted']} | {worst} |")
    cases = sum(sum(c.values()) for c in table.values())
    print(f"\n{cases} cases in {time.monotonic() - start:.0f} s")
    for line in bad:
        print("  " + line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
