"""Training recipes for a default model that knows real traces, cross-validated on them.

    .venv/bin/python scripts/shapes_recipes.py [--repeats 3] [--seed 0] [RECIPE ...]
    .venv/bin/python scripts/shapes_recipes.py --list
    .venv/bin/python scripts/shapes_recipes.py --build RECIPE --out model.npz
    .venv/bin/python scripts/shapes_recipes.py --gestures RECIPE [--gesture-seed 8]

Issue 11 asks for a default model that scores at least 80 % on real traces it was not
trained on. The honest measure here is cross-validation on the 213 dev traces
(``../shared/data/yolo-traces/dev.txt``, or ``$YOLO_SHARED_DIR``) with each recipe's own
training code run on every training split: repeated stratified 10-fold CV, the same folds
as ``benchmarks/shapes_benchmark.py`` (same seed → same folds, so ``c'`` here is its
(c') row exactly). Every recipe is forest + rocket head (``yolo_robot.shapes.training``'s
parameters unless a recipe says otherwise) trained on the training folds' dev traces, plus
synthetic traces of some shapes (the real data has only five: a shipped model must also
answer circle and forward_and_back, which exist only in ``synth``), possibly down-weighted,
and optional variance reduction (more trees, several rocket kernel draws in one head).

Printed per recipe: accuracy of the model's own answer (``classify``, with its ``none``
threshold 0.3: a ``none`` is wrong), mean ± std over the repeats and each repeat; argmax
accuracy (the best class, never ``none``: a separate, labelled figure, not the target);
how many real traces per pass were answered ``circle`` / ``forward_and_back`` (always
wrong here) and ``none``; the median time of one classification. No hyper-parameter was
chosen by inner CV: each recipe's settings were fixed before it was run, and all recipes
were compared on the same outer folds (docs/shapes.md says how many).

``--build RECIPE --out FILE`` trains the recipe on all 213 dev traces (a model for
``benchmarks/gestures.py --model FILE``; it cannot be scored on dev.txt, which it saw);
``--gestures RECIPE`` trains it so and plays ``gestures.py``'s hand gestures through the
session (gesture recognition), which also works for the ``default…+…`` recipes: blends of
the shipped model and a dev-trained one, two models that are not one file.
Needs the ``train`` extra (scikit-learn).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from yolo_robot.shapes import synth
from yolo_robot.shapes.base import UNKNOWN, Point, Recognition
from yolo_robot.shapes.build_default_model import (
    ATTRIBUTION,
    DEFAULT_SEED,
    Features,
    dev_path,
    read_dev,
)
from yolo_robot.shapes.evaluation import stratified_folds
from yolo_robot.shapes.forest import Forest
from yolo_robot.shapes.geometry import Array
from yolo_robot.shapes.model import (
    DEFAULT_ROCKET_MARGIN,
    DEFAULT_THRESHOLD,
    ForestRecognizer,
    load_recognizer,
)
from yolo_robot.shapes.rocket import Rocket, RocketHead
from yolo_robot.shapes.training import FOREST_PARAMS
from yolo_robot.vocab import Shape

C, F = Shape.CIRCLE, Shape.FORWARD_AND_BACK
FIVE = (Shape.SPIKES, Shape.CURVED, Shape.LOOPS, Shape.STRAIGHT, Shape.RECT)
ORDER = [s.value for s in Shape]
#: The synthetic pool: ``synth.dataset(SYNTHETIC_POOL, default_rng(DEFAULT_SEED))``; a recipe
#: takes the first N of each shape from it.
SYNTHETIC_POOL = 300


@dataclass(frozen=True)
class Recipe:
    """How one model is trained from the training folds' dev traces."""

    doc: str
    #: synthetic traces per shape added to the dev traces (shapes not named: none)
    synthetic: dict[Shape, int] = field(default_factory=dict)
    #: sample weight of those synthetic traces per shape (dev traces weigh 1)
    weight: dict[Shape, float] = field(default_factory=dict)
    #: ExtraTrees parameters over ``training.FOREST_PARAMS``
    params: dict[str, Any] = field(default_factory=dict)
    #: rocket kernel draws (seeds) in the head: 1 is the shipped head's size
    blocks: int = 1
    #: with several blocks: one ridge on all of them ("one"), or one per block, averaged ("avg")
    block_ridge: str = "one"
    dilations: tuple[int, ...] = (1, 2, 3)
    rocket_weight: float = 0.5
    rocket_margin: float | None = DEFAULT_ROCKET_MARGIN
    #: False: the member is trained on the dev traces only (never answers circle / fab)
    forest_synthetic: bool = True
    head_synthetic: bool = True
    #: the answer blends the shipped (synthetic-only) default model's probabilities with
    #: this weight into the dev-trained model's (None: the dev-trained model alone)
    default_weight: float | None = None


def cf(n: int, **kw: Any) -> dict[str, Any]:
    return {"synthetic": {C: n, F: n}, **kw}


RECIPES: dict[str, Recipe] = {
    # baseline: (c') of shapes_benchmark.py, five classes, real traces only
    "c'": Recipe("(c') dev only, 5 classes"),
    # idea 1: synthetic traces only for the two shapes the dev data lacks
    "cf40": Recipe("dev + 40 synthetic circle and fwd_back", **cf(40)),
    "cf100": Recipe("dev + 100 synthetic circle and fwd_back", **cf(100)),
    "cf300": Recipe("dev + 300 synthetic circle and fwd_back", **cf(300)),
    "cf100w0.3": Recipe(
        "dev + 100 circle/fwd_back at weight 0.3", **cf(100, weight={C: 0.3, F: 0.3})
    ),
    "cf100+five20": Recipe(
        "dev + 100 circle/fwd_back + 20 of each real shape",
        synthetic={C: 100, F: 100, **dict.fromkeys(FIVE, 20)},
    ),
    "cf100+five100w0.1": Recipe(
        "dev + 100 circle/fwd_back + 100 of each real shape at weight 0.1",
        synthetic={C: 100, F: 100, **dict.fromkeys(FIVE, 100)},
        weight=dict.fromkeys(FIVE, 0.1),
    ),
    "cf100-forest-dev": Recipe(
        "cf100, forest on dev only (only the head knows circle/fab)",
        **cf(100, forest_synthetic=False),
    ),
    "cf100-head-dev": Recipe(
        "cf100, head on dev only (only the forest knows circle/fab)",
        **cf(100, head_synthetic=False),
    ),
    "cf300-forest-dev": Recipe("cf300, forest on dev only", **cf(300, forest_synthetic=False)),
    "cf300-head-dev": Recipe("cf300, head on dev only", **cf(300, head_synthetic=False)),
    # idea 2: variance reduction
    "c'-400trees": Recipe("c' with 400 trees", params={"n_estimators": 400}),
    "c'-2heads": Recipe("c' with 2 rocket draws, one ridge", blocks=2),
    "c'-3heads": Recipe("c' with 3 rocket draws, one ridge", blocks=3),
    "c'-3heads-avg": Recipe(
        "c' with 3 rocket draws, 3 ridges averaged", blocks=3, block_ridge="avg"
    ),
    "c'-400trees-3heads": Recipe(
        "c' with 400 trees and 3 rocket draws", params={"n_estimators": 400}, blocks=3
    ),
    "cf100-400trees": Recipe("cf100 with 400 trees", **cf(100, params={"n_estimators": 400})),
    "cf100-2heads": Recipe("cf100 with 2 rocket draws", **cf(100, blocks=2)),
    "cf100-2heads-avg": Recipe(
        "cf100 with 2 rocket draws, averaged", **cf(100, blocks=2, block_ridge="avg")
    ),
    "cf100-3heads": Recipe("cf100 with 3 rocket draws", **cf(100, blocks=3)),
    "cf100-400trees-3heads": Recipe(
        "cf100 with 400 trees and 3 rocket draws",
        **cf(100, params={"n_estimators": 400}, blocks=3),
    ),
    "cf100-head-dev-3heads": Recipe(
        "cf100, head on dev only, 3 rocket draws", **cf(100, head_synthetic=False, blocks=3)
    ),
    # idea 3: the members' balance and the head's dilations
    "c'-rocket0.3": Recipe("c' with the head weighing 0.3", rocket_weight=0.3),
    "c'-rocket0.7": Recipe("c' with the head weighing 0.7", rocket_weight=0.7),
    "c'-always-blend": Recipe("c' without the cascade", rocket_margin=None),
    "c'-dil12358": Recipe("c' with dilations 1, 2, 3, 5, 8", dilations=(1, 2, 3, 5, 8)),
    # idea 4: the shipped synthetic-only model blended with a dev-trained one (two models)
    "default0.5+c'": Recipe("shipped default 0.5 + c' 0.5 (c' padded to 7)", default_weight=0.5),
    "default0.4+cf100": Recipe("shipped default 0.4 + cf100 0.6", **cf(100, default_weight=0.4)),
    "default0.5+cf100": Recipe("shipped default 0.5 + cf100 0.5", **cf(100, default_weight=0.5)),
    "default0.6+cf100": Recipe("shipped default 0.6 + cf100 0.4", **cf(100, default_weight=0.6)),
}


class Blend:
    """The shipped default model and a dev-trained one, probabilities averaged (threshold 0.3).

    Not a model file: both members run (no shared cascade), so it is about twice as slow.
    """

    def __init__(self, dev: ForestRecognizer, weight: float) -> None:
        self.default = load_recognizer()
        self.dev = dev
        self.weight = weight
        self.classes = self.default.classes
        self._cols = [dev.classes.index(c) if c in dev.classes else -1 for c in self.classes]

    def proba(self, points: Sequence[Point] | Array) -> Array | None:
        a = self.default.proba(points)
        b = self.dev.proba(points)
        if a is None or b is None:
            return None
        bb = np.array([b[i] if i >= 0 else 0.0 for i in self._cols])
        return np.asarray(self.weight * a + (1.0 - self.weight) * bb, dtype=np.float64)

    def classify(self, points: Sequence[Point]) -> Recognition:
        p = self.proba(points)
        if p is None:
            return UNKNOWN
        i = int(np.argmax(p))
        if not p[i] >= DEFAULT_THRESHOLD:
            return Recognition(Shape.NONE, float(p[i]))
        return Recognition(self.classes[i], float(p[i]))


class Trainer:
    """Trains recipes; path features and signals are computed once per trace."""

    def __init__(self) -> None:
        sx, sy = synth.dataset(SYNTHETIC_POOL, np.random.default_rng(DEFAULT_SEED))
        self.pool = list(zip(sx, sy, strict=True))
        self.cache = Features()

    def synthetic(self, counts: dict[Shape, int]) -> tuple[list[Array], list[Shape]]:
        seen: dict[Shape, int] = {}
        xs: list[Array] = []
        ys: list[Shape] = []
        for x, y in self.pool:
            if seen.get(y, 0) < counts.get(y, 0):
                xs.append(x)
                ys.append(y)
                seen[y] = seen.get(y, 0) + 1
        return xs, ys

    def fit(
        self,
        x: Sequence[Array],
        y: Sequence[Shape],
        r: Recipe,
        *,
        seed: int = 0,
        info: dict[str, Any] | None = None,
    ) -> ForestRecognizer | Blend:
        """The recipe's model trained on ``x``; a :class:`Blend` when it has a default weight."""
        from sklearn.ensemble import ExtraTreesClassifier

        sx, sy = self.synthetic(r.synthetic)
        (feats, fkeep), (sig, skeep) = self.cache.of([*x, *sx])
        labels = np.array([s.value for s in [*y, *sy]])
        weight = np.array([1.0] * len(x) + [r.weight.get(s, 1.0) for s in sy])
        real = np.zeros(labels.shape[0], dtype=bool)
        real[: len(x)] = True
        classes = sorted(set(labels.tolist()), key=ORDER.index)
        idx = np.array([classes.index(v) for v in labels])
        fuse = fkeep.astype(bool) & (real | r.forest_synthetic)
        p = {**FOREST_PARAMS, **r.params}
        model = ExtraTreesClassifier(random_state=seed, n_jobs=1, **p)
        model.fit(feats[fuse[fkeep]].astype(np.float32), idx[fuse], sample_weight=weight[fuse])
        forest = Forest.from_sklearn(model)
        if model.classes_.shape[0] < len(classes):  # a member that never saw some classes
            value = np.zeros((forest.value.shape[0], len(classes)), dtype=np.float16)
            value[:, model.classes_.astype(np.int64)] = forest.value
            forest = Forest(
                forest.feature, forest.threshold, forest.left, forest.right, value,
                forest.roots, forest.depth,
            )  # fmt: skip
        suse = skeep.astype(bool) & (real | r.head_synthetic)
        head = self.head(sig[suse[skeep]], idx[suse], len(classes), weight[suse], r, seed)
        rec = ForestRecognizer(
            forest,
            [Shape.parse(c) for c in classes],
            rocket=head,
            rocket_weight=r.rocket_weight,
            rocket_margin=r.rocket_margin,
            info=info,
        )
        return rec if r.default_weight is None else Blend(rec, r.default_weight)

    @staticmethod
    def head(sig: Array, y: Array, n_classes: int, w: Array, r: Recipe, seed: int) -> RocketHead:
        """``training.train_rocket_head`` with sample weights and several kernel draws."""
        from sklearn.linear_model import RidgeClassifierCV
        from sklearn.preprocessing import StandardScaler

        rng = np.random.default_rng(seed)
        ref = sig[np.sort(rng.permutation(sig.shape[0])[:300])]
        draws = [
            Rocket.fit(ref, seed=seed + 1000 * b, dilations=r.dilations) for b in range(r.blocks)
        ]

        def ridge(f: Array) -> tuple[Array, Array]:
            sc = StandardScaler().fit(f, sample_weight=w)
            fit = RidgeClassifierCV(alphas=np.logspace(-1, 5, 13))
            fit.fit(sc.transform(f), y, sample_weight=w)
            coef = np.zeros((n_classes, f.shape[1]))
            icpt = np.full(n_classes, -1.0)
            present = fit.classes_.astype(np.int64)
            scale = np.where(sc.scale_ > 0, sc.scale_, 1.0)
            cw = np.atleast_2d(fit.coef_) / scale
            coef[present] = cw
            icpt[present] = np.atleast_1d(fit.intercept_) - cw @ sc.mean_
            if present.shape[0] < n_classes:  # a class the head never saw: never its answer
                icpt[np.setdiff1d(np.arange(n_classes), present)] = -30.0
            return coef, icpt

        rocket = Rocket(
            np.concatenate([d.dilations for d in draws]),
            np.concatenate([d.order for d in draws]),
            np.concatenate([d.bias for d in draws]),
        )
        if r.blocks == 1 or r.block_ridge == "one":
            coef, icpt = ridge(rocket.transform(sig))
        else:  # mean of the blocks' scores = one head with the blocks' coefficients / n
            parts = [ridge(d.transform(sig)) for d in draws]
            coef = np.concatenate([c for c, _ in parts], axis=1) / r.blocks
            icpt = np.mean([i for _, i in parts], axis=0)
        return RocketHead(rocket, coef.astype(np.float32), icpt.astype(np.float32))


@dataclass
class Result:
    accuracy: list[float]
    argmax: list[float]
    seven: float  # real traces answered circle / forward_and_back, per pass
    none: float
    median_us: float


def cross_validate(
    trainer: Trainer,
    recipe: Recipe,
    x: Sequence[Array],
    y: Sequence[Shape],
    *,
    repeats: int,
    seed: int,
) -> Result:
    """``evaluation.cross_validate``'s folds (same rng use), with more per-trace figures."""
    rng = np.random.default_rng(seed)
    acc: list[float] = []
    arg: list[float] = []
    seven = none = 0
    lat: list[float] = []
    for _ in range(repeats):
        right = best = 0
        for test in stratified_folds(y, 10, rng):
            held = set(test.tolist())
            train = [i for i in range(len(y)) if i not in held]
            rec = trainer.fit([x[i] for i in train], [y[i] for i in train], recipe)
            for i in test.tolist():
                t0 = time.perf_counter()
                got = rec.classify(x[i]).shape
                lat.append((time.perf_counter() - t0) * 1e6)
                right += got is y[i]
                none += got is Shape.NONE
                seven += got in (C, F)
                p = rec.proba(x[i])
                best += p is not None and rec.classes[int(np.argmax(p))] is y[i]
        acc.append(right / len(y))
        arg.append(best / len(y))
    return Result(acc, arg, seven / repeats, none / repeats, float(np.median(lat)))


def play_gestures(name: str, rec: ForestRecognizer | Blend, per_shape: int, seed: int) -> int:
    """``gestures.py --per-shape N --seed S``'s gestures, gesture recognition, this model."""
    import random

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import gestures

    r = random.Random(seed)
    drawn = [gestures.hand(s, r) for _ in range(per_shape) for s in Shape.drawable()]
    got = [a for a, _ in gestures.run(drawn, rec, "gesture", seed)]
    print(f"{len(drawn)} gestures ({per_shape} per shape), seed {seed}")
    gestures.report(f"gesture  {name} (trained on all dev traces)", drawn, got)
    gestures.confusion(drawn, got)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    ap.add_argument("recipes", nargs="*", help="recipe names (default: all)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--data", type=Path, default=None)
    ap.add_argument("--list", action="store_true", help="list the recipes and exit")
    ap.add_argument("--build", metavar="RECIPE", help="train RECIPE on all dev traces")
    ap.add_argument("--out", type=Path, default=Path("recipe.npz"))
    ap.add_argument(
        "--gestures",
        metavar="RECIPE",
        help="train RECIPE on all dev traces and play benchmarks/gestures.py's hand gestures",
    )
    ap.add_argument("--per-shape", type=int, default=30, help="gestures per shape (--gestures)")
    ap.add_argument("--gesture-seed", type=int, default=8, help="gesture seed (--gestures)")
    args = ap.parse_args(argv)
    if args.list:
        for name, r in RECIPES.items():
            print(f"{name:24s} {r.doc}")
        return 0
    one = args.build or args.gestures
    names = [one] if one else (args.recipes or list(RECIPES))
    unknown = [n for n in names if n not in RECIPES]
    if unknown:
        print(f"unknown recipe(s): {', '.join(unknown)} (see --list)", file=sys.stderr)
        return 2
    try:
        x, y = read_dev(args.data)
    except FileNotFoundError as exc:
        print(f"{exc}; nothing to measure")
        return 2
    trainer = Trainer()
    if one:
        info = {"recipe": one, "data": f"{len(x)} dev traces", "attribution": ATTRIBUTION}
        rec = trainer.fit(x, y, RECIPES[one], info=info)
        if args.gestures:
            return play_gestures(one, rec, args.per_shape, args.gesture_seed)
        if not isinstance(rec, ForestRecognizer):
            print(f"{one} is two models, not one file (use --gestures)", file=sys.stderr)
            return 2
        rec.save(args.out)
        print(f"wrote {args.out} (recipe {one}, trained on all {len(x)} dev traces)")
        return 0
    print(f"{len(x)} real traces from {args.data or dev_path()}")
    print(f"{args.repeats} x stratified 10-fold CV, seed {args.seed}, same folds for all")
    print("accuracy: the model's own answer (classify, none below 0.3 is wrong);")
    print("argmax: its best class, never none (not the target); c/fb, none: real traces")
    print("answered circle or forward_and_back / none, per pass over the 213")
    print()
    print(f"{'recipe':24s} {'accuracy':>14s}  {'repeats':20s} {'argmax':>7s} "
          f"{'c/fb':>5s} {'none':>5s} {'median':>8s} {'time':>6s}")  # fmt: skip
    for name in names:
        t0 = time.perf_counter()
        res = cross_validate(trainer, RECIPES[name], x, y, repeats=args.repeats, seed=args.seed)
        reps = " ".join(f"{100 * a:.1f}" for a in res.accuracy)
        acc = f"{100 * np.mean(res.accuracy):5.1f} % ± {100 * np.std(res.accuracy):3.1f}"
        print(
            f"{name:24s} {acc}  {reps:20s} {100 * np.mean(res.argmax):5.1f} % "
            f"{res.seven:5.1f} {res.none:5.1f} {res.median_us:5.0f} µs "
            f"{time.perf_counter() - t0:4.0f} s",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
