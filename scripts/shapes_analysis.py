"""The figures of docs/shapes.md beyond the benchmark table, each from one command.

    .venv/bin/python scripts/shapes_analysis.py cascade [--repeats 20]
    .venv/bin/python scripts/shapes_analysis.py seeds   [--seeds 0 1 2 3 2026]
    .venv/bin/python scripts/shapes_analysis.py errors  [--repeats 10] [--seed 0]

All on the 213 real traces of ``../shared/data/yolo-traces/dev.txt`` (override the shared
folder with $YOLO_SHARED_DIR; the traces are read there, never copied).

``cascade``: how often the default model's rocket head is sure (margin 0.5, and 0.6), how
often the blend would have answered otherwise and who was right, the time of ``classify``
when the head answers alone and when both members run, and the time of each member (the
head with its signals; the 56 path features and the forest).

``seeds``: how much of the default model's accuracy is the luck of the head's random draw.
The default recipe (1000 synthetic traces per shape, seed 2026, the shipped forest) with
the head retrained under other seeds, always blending, five shapes; then the 3 × 3 grid of
blend weights 0.3/0.5/0.7 and softmax scales 1.5/3/6 with the shipped head. Needs the
``train`` extra; a few minutes.

``errors``: the error analysis of (c') (forest + rocket head trained on the training
folds), on the benchmark's folds: out-of-fold answers of every trace in every repeat, the
confusion matrix (mean over the repeats), how stable the errors are, the traces that are
always or mostly wrong (line numbers in dev.txt from 0), and how the default model (which
never saw a real trace) does on them. Needs the ``train`` extra; a minute or two.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time
from collections import Counter
from collections.abc import Sequence

import numpy as np

from yolo_robot.shapes import load_recognizer
from yolo_robot.shapes.build_default_model import dev_path, read_dev
from yolo_robot.shapes.evaluation import evaluate, stratified_folds
from yolo_robot.shapes.features import features_of_resampled, prepare
from yolo_robot.shapes.geometry import Array
from yolo_robot.shapes.model import ForestRecognizer
from yolo_robot.shapes.rocket import channels
from yolo_robot.vocab import Shape

FIVE = (Shape.SPIKES, Shape.CURVED, Shape.LOOPS, Shape.STRAIGHT, Shape.RECT)


def load_dev() -> tuple[list[Array], list[Shape]]:
    try:
        x, y = read_dev()
    except FileNotFoundError as exc:
        raise SystemExit(f"{exc}; nothing to measure") from None
    print(f"{len(x)} real traces from {dev_path()}")
    return x, y


def pct(n: float, d: float) -> str:
    return f"{100 * n / d:.1f} %" if d else "-"


# --- cascade -------------------------------------------------------------------------


def cmd_cascade(args: argparse.Namespace) -> int:
    x, y = load_dev()
    default = load_recognizer()
    for name, rec in (("7 shapes", default), ("5 shapes", default.restricted(FIVE))):
        assert rec.rocket is not None
        mask = rec._mask if rec._mask is not None else np.ones(len(rec.classes))
        for margin in (0.5, 0.6):
            sure = overturned = head_right = blend_right = 0
            for pts, truth in zip(x, y, strict=True):
                q = prepare(pts)
                sig = channels(q) if q is not None else None
                if q is None or sig is None:
                    continue
                head = rec.rocket.proba(sig) * mask
                top = np.sort(head)
                if top[-1] - top[-2] < margin:
                    continue
                sure += 1
                blend = rec.proba(pts, cascade=False)
                assert blend is not None
                a = rec.classes[int(np.argmax(head))]
                b = rec.classes[int(np.argmax(blend * mask))]
                if a is not b:
                    overturned += 1
                    head_right += a is truth
                    blend_right += b is truth
            acc = evaluate(rec.with_rocket_margin(margin), x, y).accuracy
            print(
                f"{name}, margin {margin}: head sure for {sure} of {len(x)} "
                f"({pct(sure, len(x))}); the blend answers otherwise on {overturned} of them "
                f"(head right {head_right}, blend right {blend_right}); "
                f"accuracy {100 * acc:.1f} %"
            )
    rec = default
    assert rec.rocket is not None
    head_us: list[float] = []
    forest_us: list[float] = []
    for _ in range(args.repeats):
        for pts in x:
            q = prepare(pts)
            if q is None:
                continue
            t0 = time.perf_counter()
            sig = channels(q)
            if sig is not None:
                rec.rocket.proba(sig)
            t1 = time.perf_counter()
            f = features_of_resampled(q)
            if f is not None:
                rec.forest.predict_proba(f)
            t2 = time.perf_counter()
            head_us.append((t1 - t0) * 1e6)
            forest_us.append((t2 - t1) * 1e6)
    alone: list[float] = []
    both: list[float] = []
    margin = rec.rocket_margin if rec.rocket_margin is not None else 2.0
    for _ in range(args.repeats):
        for pts in x:
            t0 = time.perf_counter()
            rec.classify(pts)
            us = (time.perf_counter() - t0) * 1e6
            q = prepare(pts)
            sig = channels(q) if q is not None else None
            if sig is None:
                continue
            top = np.sort(rec.rocket.proba(sig))
            (alone if top[-1] - top[-2] >= margin else both).append(us)
    print(
        f"classify, default model (cascade), median over {args.repeats} x {len(x)}: "
        f"head alone {statistics.median(alone):.0f} µs ({len(alone) // args.repeats} paths), "
        f"both members {statistics.median(both):.0f} µs ({len(both) // args.repeats} paths)"
    )
    print(
        f"per path, median over {args.repeats} x {len(x)}: rocket signals + head "
        f"{statistics.median(head_us):.0f} µs; 56 path features + forest "
        f"{statistics.median(forest_us):.0f} µs (both after the same clean + resample)"
    )
    return 0


# --- seeds ---------------------------------------------------------------------------


def cmd_seeds(args: argparse.Namespace) -> int:
    from yolo_robot.shapes import synth
    from yolo_robot.shapes.build_default_model import DEFAULT_PER_CLASS, DEFAULT_SEED
    from yolo_robot.shapes.training import signal_tensor, train_rocket_head

    x, y = load_dev()
    shipped = load_recognizer()
    assert shipped.rocket is not None

    def score(rec: ForestRecognizer) -> float:
        return evaluate(rec.with_rocket_margin(None).restricted(FIVE), x, y).accuracy

    t0 = time.perf_counter()
    traces, labels = synth.dataset(DEFAULT_PER_CLASS, np.random.default_rng(DEFAULT_SEED))
    sig, keep = signal_tensor(traces)
    names = [c.value for c in shipped.classes]
    y_sig = np.array([names.index(s.value) for s, k in zip(labels, keep, strict=True) if k])
    print(f"default recipe's {len(traces)} synthetic traces ({time.perf_counter() - t0:.0f} s)")
    results: list[float] = []
    for seed in args.seeds:
        t0 = time.perf_counter()
        head = train_rocket_head(sig, y_sig, len(names), seed=seed)
        r = ForestRecognizer(
            shipped.forest,
            shipped.classes,
            threshold=shipped.threshold,
            rocket=head,
            rocket_weight=shipped.rocket_weight,
            rocket_margin=None,
        )
        same = bool(
            np.array_equal(head.coef, shipped.rocket.coef)
            and np.array_equal(head.intercept, shipped.rocket.intercept)
        )
        acc = score(r)
        results.append(acc)
        print(
            f"rocket seed {seed:5d}: always blend, 5 shapes {100 * acc:.1f} %"
            f"{'  (the shipped head, bit for bit)' if same else ''}"
            f"  ({time.perf_counter() - t0:.0f} s)"
        )
    print(
        f"mean {100 * statistics.mean(results):.1f} %, "
        f"range {100 * min(results):.1f}-{100 * max(results):.1f} %"
    )
    print("shipped head, always blend, 5 shapes: blend weight × softmax scale")
    grid: list[float] = []
    for w in (0.3, 0.5, 0.7):
        row = []
        for scale in (1.5, 3.0, 6.0):
            head = dataclasses.replace(shipped.rocket, scale=scale)
            r = ForestRecognizer(
                shipped.forest, shipped.classes, threshold=shipped.threshold,
                rocket=head, rocket_weight=w, rocket_margin=None,
            )  # fmt: skip
            acc = score(r)
            grid.append(acc)
            row.append(f"{100 * acc:5.1f} %")
        print(
            f"  weight {w}: "
            + "  ".join(f"scale {s}: {v}" for s, v in zip((1.5, 3, 6), row, strict=True))
        )
    print(f"grid spans {100 * min(grid):.1f}-{100 * max(grid):.1f} %")
    return 0


# --- errors --------------------------------------------------------------------------


def cmd_errors(args: argparse.Namespace) -> int:
    from yolo_robot.shapes.training import train_forest

    x, y = load_dev()
    n = len(y)
    classes = [s for s in FIVE if s in set(y)]
    # out-of-fold answers, exactly as evaluation.cross_validate makes the folds
    answers = np.empty((args.repeats, n), dtype=object)
    rng = np.random.default_rng(args.seed)
    t0 = time.perf_counter()
    for r in range(args.repeats):
        for test in stratified_folds(y, 10, rng):
            tset = set(test.tolist())
            train = [i for i in range(n) if i not in tset]
            rec = train_forest(
                [x[i] for i in train], [y[i] for i in train], seed=args.seed, rocket=True
            )
            for i in test.tolist():
                answers[r, i] = rec.classify(x[i]).shape
    right = np.array([[answers[r, i] is y[i] for i in range(n)] for r in range(args.repeats)])
    accs = right.mean(axis=1)
    print(
        f"(c') forest + rocket head, {args.repeats} x stratified 10-fold CV, seed {args.seed} "
        f"({time.perf_counter() - t0:.0f} s): {100 * accs.mean():.1f} % ± {100 * accs.std():.1f}"
    )
    cols = [*classes, Shape.NONE]
    print("confusion, one pass over the traces (sum over the repeats / repeats); rows: truth")
    print(" " * 15 + "".join(f"{c.value:>9s}" for c in cols) + "   recall")
    for c in classes:
        idx = [i for i in range(n) if y[i] is c]
        counts = Counter(answers[r, i] for r in range(args.repeats) for i in idx)
        row = [counts.get(k, 0) / args.repeats for k in cols]
        recall = counts.get(c, 0) / (args.repeats * len(idx))
        print(
            f"{c.value:9s}({len(idx):3d})"
            + "".join(f"{v:9.1f}" for v in row)
            + f"   {100 * recall:.1f} %"
        )
    wrong = (~right).sum(axis=0)
    always_right = [i for i in range(n) if wrong[i] == 0]
    always_wrong = [i for i in range(n) if wrong[i] == args.repeats]
    mostly = [i for i in range(n) if args.repeats / 2 <= wrong[i] < args.repeats]
    print(
        f"right in all {args.repeats} repeats: {len(always_right)}; wrong in all: "
        f"{len(always_wrong)}; wrong in at least half (not all): {len(mostly)}"
    )

    def describe(ids: Sequence[int]) -> str:
        out = []
        for i in ids:
            top = Counter(answers[r, i] for r in range(args.repeats)).most_common(1)[0][0]
            out.append(f"#{i} {y[i].value}→{top.value}")
        return ", ".join(out)

    print("always wrong:", describe(always_wrong))
    print("mostly wrong:", describe(mostly))
    default = load_recognizer()
    for name, rec in (("7 shapes", default), ("5 shapes", default.restricted(FIVE))):
        got = {i: rec.classify(x[i]).shape for i in range(n)}
        aw = [i for i in always_wrong if got[i] is not y[i]]
        same = [
            i
            for i in aw
            if got[i] is Counter(answers[r, i] for r in range(args.repeats)).most_common(1)[0][0]
        ]
        ar = [i for i in always_right if got[i] is not y[i]]
        print(
            f"default model ({name}): wrong on {len(aw)} of the {len(always_wrong)} always-wrong "
            f"traces ({len(same)} with the same answer as (c')), on {len(ar)} of the "
            f"{len(always_right)} never-wrong ones"
        )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("cascade", help="how often the head answers alone, and member times")
    c.add_argument("--repeats", type=int, default=20)
    s = sub.add_parser("seeds", help="accuracy over rocket seeds, weight × scale grid")
    s.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 2026])
    e = sub.add_parser("errors", help="error analysis of (c') on the benchmark's folds")
    e.add_argument("--repeats", type=int, default=10)
    e.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    return {"cascade": cmd_cascade, "seeds": cmd_seeds, "errors": cmd_errors}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
