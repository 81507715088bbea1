"""``yolo-robot shapes``: train, evaluate, classify and record movement shapes.

    yolo-robot shapes train --data FILE... [--synthetic N] --out MODEL
    yolo-robot shapes evaluate --data FILE [--model robot|gesture|FILE | --original] [--json]
    yolo-robot shapes evaluate --from-log LOG... [--model MODEL]
    yolo-robot shapes classify FILE... [--model MODEL] [--from-log]
    yolo-robot shapes record --label NAME [--out FILE] [--device PATH] [--seconds S]

Trace files are the original's format or the project's JSON Lines (see
``yolo_robot.shapes.datasets``). numpy and the recognisers are imported inside the
commands, so ``yolo-robot --help`` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yolo_robot.checks import (
    Invalid,
    cli_integer,
    cli_number,
    cli_output_file,
    cli_rate,
    cli_seed,
    escape,
    list_of,
    number,
    parse_json,
    read_text,
)
from yolo_robot.errors import HardwareError, ModelError, TraceError
from yolo_robot.vocab import Shape

if TYPE_CHECKING:
    from yolo_robot.body.base import OpticalSensor

__all__ = ["record_trace", "register"]


def register(sub: Any) -> None:
    """Add the ``shapes`` command group to the top parser's sub-parsers."""
    p = sub.add_parser("shapes", help="train, evaluate, classify and record movement shapes")
    ssub = p.add_subparsers(dest="shapes_command", metavar="SUBCOMMAND", required=True)

    t = ssub.add_parser("train", help="train a shape model from trace files")
    t.add_argument("--data", nargs="*", default=[], type=Path, metavar="FILE")
    t.add_argument(
        "--synthetic",
        type=cli_integer(0, 100_000),
        default=0,
        metavar="N",
        help="also train on N synthetic traces per shape (all seven shapes)",
    )
    t.add_argument("--seed", type=cli_seed, default=0)
    t.add_argument(
        "--rocket",
        action="store_true",
        help="add the rocket head (convolutional features + ridge) to the forest, as the "
        "default model has",
    )
    t.add_argument(
        "--threshold",
        type=cli_number(0, 1),
        default=None,
        help="confidence below which the model answers 'none'",
    )
    t.add_argument("--out", type=cli_output_file, required=True, metavar="MODEL")
    t.add_argument("--force", action="store_true", help="replace MODEL if it exists")
    t.set_defaults(func=cmd_train)

    e = ssub.add_parser("evaluate", help="accuracy, per-class precision/recall, confusion, time")
    e.add_argument("--data", type=Path, default=None, metavar="FILE")
    e.add_argument(
        "--from-log",
        nargs="+",
        type=Path,
        default=None,
        metavar="LOG",
        help="evaluate on the recognition windows of session logs instead, labelled with "
        "what the session recognised (agreement with the logged answers)",
    )
    e.add_argument(
        "--model",
        default=None,
        metavar="robot|gesture|FILE",
        help="a shipped model by name, or a model file (default: gesture)",
    )
    e.add_argument(
        "--original",
        action="store_true",
        help="evaluate the original's method (trained on synthetic traces)",
    )
    e.add_argument("--json", action="store_true", help="print the report as JSON")
    e.set_defaults(func=cmd_evaluate)

    c = ssub.add_parser("classify", help="classify the traces of a file")
    c.add_argument("file", type=Path, nargs="+", help="trace file, or a JSON list of [x, y] points")
    c.add_argument(
        "--model",
        default=None,
        metavar="robot|gesture|FILE",
        help="a shipped model by name, or a model file (default: gesture)",
    )
    c.add_argument(
        "--from-log",
        action="store_true",
        help="FILE is a session log: classify each logged recognition window (and each "
        "whole touch) again from the raw movement the log keeps",
    )
    c.set_defaults(func=cmd_classify)

    r = ssub.add_parser("record", help="record a labelled trace from the optical sensor / a mouse")
    r.add_argument("--label", required=True, help=f"one of {Shape.choices()}")
    r.add_argument(
        "--out",
        type=cli_output_file,
        default=Path("recordings.jsonl"),
        help="the trace file the recording is added to (default recordings.jsonl)",
    )
    r.add_argument("--device", default=None, help="evdev device (default: the first mouse)")
    r.add_argument(
        "--seconds", type=cli_number(0, 3600, low_open=True), default=5.0, help="how long to record"
    )
    r.add_argument("--rate", type=cli_rate, default=50.0, help="samples per second")
    r.set_defaults(func=cmd_record)


def _recognizer(model: str | None) -> Any:
    from yolo_robot.shapes import load_recognizer

    return load_recognizer(model)


def cmd_train(args: argparse.Namespace) -> int:
    import numpy as np

    if args.out.exists() and not args.force:  # said before minutes of training
        raise ModelError(f"{args.out}: exists; not replacing it (use --force)")

    from yolo_robot.shapes import synth
    from yolo_robot.shapes.datasets import read_traces

    try:
        import sklearn  # noqa: F401 - only to fail early with a clear message

        from yolo_robot.shapes.training import train_forest
    except ImportError:
        print(
            "yolo-robot: training needs scikit-learn: pip install 'yolo-robot[train]'",
            file=sys.stderr,
        )
        return 1
    x: list[Any] = []
    y: list[Shape] = []
    for f in args.data:
        for tr in read_traces(f):
            x.append(tr.points)
            y.append(tr.label)
    if args.synthetic > 0:
        sx, sy = synth.dataset(args.synthetic, np.random.default_rng(args.seed))
        x += sx
        y += sy
    if not x:
        print(
            "yolo-robot: nothing to train on: give --data FILE... and/or --synthetic N",
            file=sys.stderr,
        )
        return 2
    kw: dict[str, Any] = {}
    if args.threshold is not None:
        kw["threshold"] = args.threshold
    from yolo_robot.shapes.model import DATA_SHA256

    info = {
        "data": [str(f) for f in args.data],
        DATA_SHA256: [_file_sha256(Path(f)) for f in args.data],
        "synthetic_per_shape": args.synthetic,
    }
    try:
        model = train_forest(x, y, seed=args.seed, info=info, rocket=args.rocket, **kw)
    except ValueError as exc:  # e.g. no trace moves enough to have features
        sources = ", ".join(str(f) for f in args.data) or "the synthetic traces"
        raise TraceError(sources, [f"cannot train: {exc}"]) from None
    model.save(args.out)
    print(
        f"trained on {len(x)} traces ({', '.join(c.value for c in model.classes)}); "
        f"wrote {args.out}"
    )
    return 0


def _file_sha256(path: Path) -> str:
    import hashlib

    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as exc:
        raise TraceError(str(path), [f"cannot read it: {exc.strerror or exc}"]) from None


def cmd_evaluate(args: argparse.Namespace) -> int:
    from yolo_robot.shapes import OriginalRecognizer
    from yolo_robot.shapes.datasets import read_traces
    from yolo_robot.shapes.evaluation import evaluate

    if args.from_log:
        traces = log_traces(args.from_log)
        if not traces:
            raise TraceError(
                str(args.from_log[0]), ["no shape windows with paths (a log made before paths?)"]
            )
    elif args.data is not None:
        traces = read_traces(args.data)
    else:
        raise TraceError("evaluate", ["give --data FILE or --from-log LOG..."])
    rec = OriginalRecognizer(k=3) if args.original else _recognizer(args.model)
    trained_on = getattr(rec, "was_trained_on", None)
    if args.data is not None and callable(trained_on) and trained_on(_file_sha256(args.data)):
        print(
            f"yolo-robot: warning: in-sample: the {args.model or 'default'} model was trained "
            f"on this file ({args.data}); its accuracy here is not a measure (use the CV of "
            "docs/shapes.md, or traces it never saw)",
            file=sys.stderr,
        )
    rep = evaluate(rec, [t.points for t in traces], [t.label for t in traces])
    if args.json:
        print(json.dumps(rep.as_dict(), indent=2))
        return 0
    name = "the original's method" if args.original else f"model {getattr(rec, 'model_name', '?')}"
    print(
        f"{len(traces)} traces, accuracy {100 * rep.accuracy:.1f} %, "
        f"median classification {rep.median_us:.0f} µs ({name})"
    )
    print(f"{'shape':18s} {'precision':>9s} {'recall':>7s}")
    for name, (pr, rc) in rep.precision_recall().items():
        print(f"{name:18s} {pr:9.2f} {rc:7.2f}")
    cols = [c.value[:8] for c in rep.classes] + ["none"]
    print("confusion (rows: true, columns: recognised)")
    print(" " * 18 + " ".join(f"{c:>8s}" for c in cols))
    for c, row in zip(rep.classes, rep.confusion.tolist(), strict=True):
        print(f"{c.value:18s}" + " ".join(f"{v:8d}" for v in row))
    return 0


#: Fewest points a bare list needs to be classified (a shape needs some movement).
MIN_POINTS = 2


def _points_file(path: Path) -> list[tuple[float, float]] | None:
    """A bare JSON list of [x, y] points, or None when the file is something else (a trace
    file); a list that is not points is a ``TraceError`` saying what is wrong with it."""
    from yolo_robot.shapes.datasets import MAX_COORDINATE, MAX_TRACE_FILE_BYTES

    try:
        obj = parse_json(read_text(path, MAX_TRACE_FILE_BYTES))
    except Invalid:
        return None  # not one JSON value: read_traces says what it is
    if not isinstance(obj, list):
        return None
    try:
        points = list_of(
            list_of(number(-MAX_COORDINATE, MAX_COORDINATE, what="a coordinate"), length=2),
            min_length=MIN_POINTS,
            what="a list of [x, y] points",
        )(obj)
    except Invalid as exc:
        raise TraceError(str(path), [str(exc)]) from None
    return [(p[0], p[1]) for p in points]


def log_traces(logs: list[Path]) -> list[Any]:
    """The recognition windows of session logs as traces labelled with the logged shape."""
    import numpy as np

    from yolo_robot.apps.research_cli import _say_skipped
    from yolo_robot.log import read_logs
    from yolo_robot.research.paths import shape_windows
    from yolo_robot.shapes.datasets import Trace

    out = []
    for log, records in read_logs(logs, _say_skipped):
        for w in shape_windows(records):
            source = f"{log.name} t={w.t:.2f} {w.window}".rstrip()
            out.append(Trace(Shape.parse(w.shape), np.asarray(w.points, dtype=float), source))
    return out


def _classify_log(rec: Any, log: Path) -> None:
    from yolo_robot.log import read_log
    from yolo_robot.planner import GestureLimits, judge_gesture
    from yolo_robot.research.paths import shape_windows, touch_paths

    records = list(read_log(log))
    windows = shape_windows(records)
    agree = 0
    for w in windows:
        r = rec.classify(w.points)
        if w.window == "gesture":  # the robot answered it after the gesture limits
            judged = judge_gesture(w.points, rec.classify, GestureLimits())
            r = r if judged is None else judged[0]
        agree += r.shape.value == w.shape
        conf = "?" if w.confidence is None else f"{w.confidence:.2f}"
        print(
            f"{log.name} t={w.t:.2f} {w.window or 'window'} ({len(w.points)} points): logged "
            f"{w.shape} {conf}, now {r.shape.value} {r.confidence:.2f}"
        )
    for p in touch_paths(records):
        r = rec.classify(list(p.points))
        print(
            f"{log.name} touch {p.start:.2f}-{p.end:.2f} s (whole path, {len(p.points)} "
            f"points): {r.shape.value} {r.confidence:.2f}"
        )
    print(f"{log.name}: {agree} of {len(windows)} windows recognised as logged")


def cmd_classify(args: argparse.Namespace) -> int:
    from yolo_robot.shapes.datasets import read_traces

    rec = _recognizer(args.model)
    for file in args.file:
        if args.from_log:
            _classify_log(rec, file)
            continue
        pts = _points_file(file)
        if pts is not None:
            r = rec.classify(pts)
            print(f"{r.shape.value} {r.confidence:.2f}")
            continue
        for tr in read_traces(file):
            r = rec.classify(tr.points)
            label = tr.label.value
            print(f"{escape(tr.source)}: {r.shape.value} {r.confidence:.2f} (labelled {label})")
    return 0


def record_trace(
    sensor: OpticalSensor,
    label: Shape,
    *,
    seconds: float,
    rate: float = 50.0,
    clock: Callable[[], float] = time.monotonic,
    sleep: Callable[[float], None] = time.sleep,
) -> Any:
    """Sum the sensor's motion into positions for ``seconds``; a Trace of the changes.

    Positions are sampled at ``rate`` Hz, as the planner does, and kept only when they
    change (the original's duplicate removal), with their time since the start.
    """
    import numpy as np

    from yolo_robot.shapes.datasets import Trace

    period = 1.0 / max(rate, 1.0)
    start = clock()
    x = y = 0
    pts: list[tuple[int, int]] = [(0, 0)]
    stamps: list[float] = [0.0]
    while True:
        now = clock() - start
        if now >= seconds:
            break
        dx, dy = sensor.read_motion()
        if dx or dy:
            x, y = x + int(dx), y + int(dy)
            pts.append((x, y))
            stamps.append(round(now, 4))
        sleep(period)
    source = f"recorded {time.strftime('%Y-%m-%dT%H:%M:%S')}"
    return Trace(label, np.asarray(pts, dtype=np.float64), source, tuple(stamps))


def _open_sensor(args: argparse.Namespace) -> OpticalSensor:
    injected = getattr(args, "sensor", None)
    if injected is not None:
        return injected  # type: ignore[no-any-return]
    try:  # by name: the Raspberry Pi drivers are optional and imported only when used
        evdev_optical = importlib.import_module("yolo_robot.body.pi.optical").EvdevOptical
    except (ImportError, AttributeError) as exc:
        raise HardwareError(f"no evdev optical sensor support here ({exc})") from exc
    sensor: OpticalSensor = evdev_optical(args.device)
    opener = getattr(sensor, "open", None)
    if callable(opener):
        opener()
    return sensor


def cmd_record(args: argparse.Namespace) -> int:
    from yolo_robot.shapes.datasets import write_jsonl

    try:
        label = Shape.parse(args.label)
    except ValueError as exc:
        raise TraceError("--label", [str(exc)]) from exc
    if label is Shape.NONE:
        raise TraceError("--label", ["'none' is not a shape to record"])
    sensor = _open_sensor(args)
    print(
        f"move the robot (or mouse) in a {label.value} for {args.seconds:g} s ...", file=sys.stderr
    )
    try:
        trace = record_trace(sensor, label, seconds=args.seconds, rate=args.rate)
    finally:
        closer = getattr(sensor, "close", None)
        if callable(closer) and getattr(args, "sensor", None) is None:
            closer()
    if len(trace.points) < 3:
        print("yolo-robot: no motion recorded; nothing saved", file=sys.stderr)
        return 1
    write_jsonl(args.out, [trace], append=True)
    print(f"saved {len(trace.points)} points labelled {label.value} to {args.out}")
    return 0
