"""Shape recognition benchmark on the real traces: who recognises children's paths best?

    .venv/bin/python benchmarks/shapes_benchmark.py [--repeats 10] [--seed 0] [--data FILE]

Repeated stratified 10-fold cross-validation on ``../shared/data/yolo-traces/dev.txt``
(213 real traces of the original robot; override the shared folder with $YOLO_SHARED_DIR),
every method on the same folds:

(a) the original's method: 4 CALI ratios + KNN, k = 3, trained on the training folds;
(b) Protractor (the $1 family), templates = the training folds;
(c) this project's recogniser (path features + extra-trees), trained on the training folds;
(c') the same plus the rocket head (MiniRocket-style features + ridge), averaged 50/50,
     the head answering alone when it is sure (the cascade, docs/shapes.md);
(r) the robot recipe (``build_default_model --model robot``: forest + rocket head on the
    real traces only, so five shapes; its own code and seed on each training split): the
    recipe of the ``robot`` model the Pi body answers with;
(d) the ``gesture`` model shipped in the package (synthetic traces only, never saw a real
    one; forest + rocket head; the default, the simulator's and the panel's),
    scored on the same test folds, over its seven shapes and restricted to the five shapes
    the real data knows, with the cascade and without it (always the 50/50 blend).

``--robot`` runs (r) and the (d) rows only, and prints the shipped ``robot`` model's score
on the same traces, which it was trained on (in-sample: not a measure of it).
``--recipes`` runs (e) only: the ``dev+synthetic`` recipe of ``build_default_model``, its own
code on each training split. The other recipes with dev traces tried for issue 11 (and
their figures) are ``scripts/shapes_recipes.py``, on the same folds.

Prints accuracy mean ± std over the repeats and the median and 90th-percentile time of one
classification (the cascade makes the times bimodal: the head alone, or both members).
Needs the ``train`` extra (scikit-learn) for (c).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from yolo_robot.shapes import OriginalRecognizer, load_recognizer
from yolo_robot.shapes.build_default_model import dev_path, read_dev
from yolo_robot.shapes.evaluation import Trainer, cross_validate
from yolo_robot.shapes.geometry import Array
from yolo_robot.shapes.model import DEFAULT_MODEL
from yolo_robot.shapes.training import train_forest
from yolo_robot.testing import ProtractorRecognizer
from yolo_robot.vocab import Shape

FIVE = (Shape.SPIKES, Shape.CURVED, Shape.LOOPS, Shape.STRAIGHT, Shape.RECT)


def recipe_trainers() -> dict[str, Trainer]:
    """(e): the ``dev+synthetic`` recipe of ``build_default_model``, exactly, trained on the
    training folds' real traces plus its synthetic traces, tested on the held-out fold."""
    from yolo_robot.shapes.build_default_model import DEV_SYNTHETIC_PER_CLASS, recipe_trainer

    name = f"(e) recipe dev+synthetic ({DEV_SYNTHETIC_PER_CLASS}/shape), train folds"
    return {name: recipe_trainer()}  # type: ignore[dict-item]


ROBOT = "(r) robot recipe (real traces only, 5 shapes), train folds"


def robot_trainers() -> dict[str, Trainer]:
    """(r) and the shipped gesture model's (d) rows: the two models' recipes side by side."""
    from yolo_robot.shapes.build_default_model import robot_trainer

    default = trainers(0)
    keep = (
        "(d) default model (synthetic only), 7 shapes",
        "(d) default model (synthetic only), 5 shapes",
    )
    return {ROBOT: robot_trainer(), **{k: default[k] for k in keep}}  # type: ignore[dict-item]


def trainers(seed: int) -> dict[str, Trainer]:
    default = load_recognizer()
    default5 = default.restricted(FIVE)
    blend5 = default.with_rocket_margin(None).restricted(FIVE)

    def original(x: Sequence[Array], y: Sequence[Shape]) -> OriginalRecognizer:
        return OriginalRecognizer(k=3).fit(x, y)

    def protractor(x: Sequence[Array], y: Sequence[Shape]) -> ProtractorRecognizer:
        return ProtractorRecognizer().fit(x, y)

    def project(x: Sequence[Array], y: Sequence[Shape]) -> object:
        return train_forest(x, y, seed=seed)

    def project_rocket(x: Sequence[Array], y: Sequence[Shape]) -> object:
        return train_forest(x, y, seed=seed, rocket=True)

    return {
        "(a) original: 4 CALI ratios + KNN k=3": original,
        "(b) Protractor ($1 family)": protractor,
        "(c) project recogniser, trained on train folds": project,  # type: ignore[dict-item]
        "(c') forest + rocket head, trained on train folds": project_rocket,  # type: ignore[dict-item]
        "(d) default model (synthetic only), 7 shapes": lambda x, y: default,
        "(d) default model (synthetic only), 5 shapes": lambda x, y: default5,
        "(d) default model, 5 shapes, always blend": lambda x, y: blend5,
    }


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="shape recognition benchmark on real traces")
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--data", type=Path, default=None)
    ap.add_argument(
        "--recipes",
        action="store_true",
        help="only (e), the dev+synthetic recipe (slow: about 6 minutes a repeat)",
    )
    ap.add_argument(
        "--robot",
        action="store_true",
        help="only (r), the robot model's recipe, and (d), the gesture model",
    )
    args = ap.parse_args(argv)
    try:
        x, y = read_dev(args.data)
    except FileNotFoundError as exc:
        print(f"{exc}; nothing to measure")
        return 2

    t0 = time.perf_counter()
    load_recognizer()
    load_ms = (time.perf_counter() - t0) * 1e3
    loads = []
    for _ in range(20):
        t0 = time.perf_counter()
        load_recognizer()
        loads.append((time.perf_counter() - t0) * 1e3)

    t0 = time.perf_counter()
    if args.recipes:
        methods = recipe_trainers()
    elif args.robot:
        methods = robot_trainers()
    else:
        methods = {**trainers(args.seed), ROBOT: robot_trainers()[ROBOT]}
    res = cross_validate(methods, x, y, k=10, repeats=args.repeats, seed=args.seed)
    took = time.perf_counter() - t0
    print(f"{len(x)} real traces from {args.data or dev_path()}")
    print(
        f"{args.repeats} x stratified 10-fold CV, seed {args.seed}, "
        f"same folds for all ({took:.0f} s)"
    )
    print()
    print(f"{'method':52s} {'accuracy':>16s} {'median':>9s} {'p90':>9s}")
    for name, r in res.items():
        acc = f"{100 * r.mean:5.1f} % ± {100 * r.std:3.1f}"
        print(f"{name:52s} {acc:>16s} {r.median_us:6.0f} µs {r.p90_us:6.0f} µs")
    size = Path(__file__).resolve().parents[1] / "src/yolo_robot/shapes/models" / DEFAULT_MODEL
    kb = size.stat().st_size / 1024 if size.exists() else float("nan")
    print()
    if args.robot:
        from yolo_robot.shapes.evaluation import evaluate

        seen = evaluate(load_recognizer("robot"), x, y).accuracy
        print(f"shipped robot model on these traces, which it was trained on: {100 * seen:.1f} %")
    print(
        f"default model: {kb:.0f} KB; load {load_ms:.1f} ms first, {np.median(loads):.1f} ms median"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
