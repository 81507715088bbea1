"""Rebuild a shape model shipped in the package: one command each, byte for byte.

    python -m yolo_robot.shapes.build_default_model --model gesture   # models/default.npz
    python -m yolo_robot.shapes.build_default_model --model robot     # models/robot.npz
    python -m yolo_robot.shapes.build_default_model [--recipe RECIPE] [--shared DIR]
                                                    [--out PATH] [--seed S]

``--model NAME`` builds a shipped model with its recipe into its file: ``gesture`` (the
simulator's and the web panel's) is the ``synthetic`` recipe, ``robot`` (the Pi body's) the
``robot`` recipe: the forest and the rocket head trained on the 213 real dev traces only,
the recipe (c') of ``benchmarks/shapes_benchmark.py`` (3 x 10-fold CV 78.7 % on them,
docs/shapes.md), so it knows the five shapes they hold.

The ``synthetic`` recipe trains on synthetic traces of all seven shapes only.
``dev+synthetic`` trains on the 213 real development traces
(``../shared/data/yolo-traces/dev.txt`` beside the repository, or ``--shared`` /
``$YOLO_SHARED_DIR``) plus synthetic traces of all seven shapes; the dev traces are from
the YOLO-Software repository by P. Alves-Oliveira, S. Gomes, A. Chandak, P. Arriaga,
G. Hoffman, A. Paiva, CC BY 4.0 (the model's metadata says so too). It is not the default:
cross-validated on the dev traces it scores no better than the synthetic-only model
(docs/shapes.md, row (e) and "Trying for 80 %"). Needs the ``train`` extra
(scikit-learn). Same data, seed and library versions → the same model file.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from yolo_robot.shapes.geometry import Array, Mask
from yolo_robot.vocab import Shape

__all__ = [
    "ATTRIBUTION",
    "DEFAULT_PER_CLASS",
    "DEFAULT_RECIPE",
    "DEFAULT_SEED",
    "DEV_SYNTHETIC_PER_CLASS",
    "MODEL_RECIPES",
    "RECIPES",
    "Features",
    "build",
    "dev_path",
    "fit_dev_synthetic",
    "fit_robot",
    "main",
    "robot_trainer",
]

DEFAULT_PER_CLASS = 1000
#: The robot recipe's rocket kernel draws (one head, one ridge): the variance reduction
#: that measured best with the real traces alone (docs/shapes.md, "Trying for 80 %").
ROBOT_ROCKET_DRAWS = 3
DEFAULT_SEED = 2026
#: Synthetic traces per shape added to the dev traces (recipe ``dev+synthetic``).
DEV_SYNTHETIC_PER_CLASS = 300
RECIPES = ("synthetic", "dev+synthetic", "robot")
#: Each shipped model's recipe (the file is ``model.SHIPPED_MODELS[name]``).
MODEL_RECIPES = {"gesture": "synthetic", "robot": "robot"}
#: The shipped model's recipe (dev+synthetic measured worse on held-out real traces).
DEFAULT_RECIPE = "synthetic"
#: The gesture model's data: made here, no recorded traces.
SYNTHETIC_ATTRIBUTION = (
    "synthetic traces made by yolo_robot.shapes.synth (this project, CC BY 4.0); no recorded traces"
)
ATTRIBUTION = (
    "dev traces from the YOLO-Software repository by P. Alves-Oliveira, S. Gomes, "
    "A. Chandak, P. Arriaga, G. Hoffman, A. Paiva, CC BY 4.0"
)

#: Since format 2 the default model also has a rocket head (MiniRocket-style features +
#: ridge), averaged 50/50 with the forest: it transfers from synthetic to real traces better
#: than the forest alone (see docs/shapes.md).
#: Smaller than the cross-validated forest: the default model ships in the wheel.
DEFAULT_MODEL_PARAMS = {"n_estimators": 80, "max_depth": 12, "min_samples_leaf": 2}


def dev_path(shared: str | os.PathLike[str] | None = None) -> Path:
    """Where the dev traces are: ``shared``, else ``$YOLO_SHARED_DIR``, else ``../shared``."""
    if shared is None:
        env = os.environ.get("YOLO_SHARED_DIR")
        base = Path(env) if env else Path(__file__).resolve().parents[3].parent / "shared"
    else:
        base = Path(shared)
    return base / "data" / "yolo-traces" / "dev.txt"


def read_dev(path: str | os.PathLike[str] | None = None) -> tuple[list[Array], list[Shape]]:
    """The dev traces' points and labels, from ``path`` or else `dev_path`.

    FileNotFoundError names the path: the benchmarks say so and measure nothing.
    """
    from yolo_robot.shapes.datasets import read_original

    where = dev_path() if path is None else Path(path)
    if not where.is_file():
        raise FileNotFoundError(f"no real traces at {where} (set YOLO_SHARED_DIR)")
    traces = read_original(where)
    return [t.points for t in traces], [t.label for t in traces]


class Features:
    """Path features and rocket signals of traces, computed once per trace (for CV)."""

    def __init__(self) -> None:
        self._rows: dict[int, tuple[Array | None, Array | None]] = {}

    def of(self, traces: Sequence[Array]) -> tuple[tuple[Array, Mask], tuple[Array, Mask]]:
        from yolo_robot.shapes.features import FEATURE_NAMES, N_RESAMPLE, path_features, prepare
        from yolo_robot.shapes.rocket import CHANNELS, channels

        frows, srows = [], []
        fkeep = np.zeros(len(traces), dtype=bool)
        skeep = np.zeros(len(traces), dtype=bool)
        for i, t in enumerate(traces):
            key = id(t)
            if key not in self._rows:
                q = prepare(t)
                self._rows[key] = (path_features(t), channels(q) if q is not None else None)
            f, s = self._rows[key]
            if f is not None:
                frows.append(f)
                fkeep[i] = True
            if s is not None:
                srows.append(s)
                skeep[i] = True
        x = np.asarray(frows, dtype=np.float64).reshape(-1, len(FEATURE_NAMES))
        sig = np.asarray(srows, dtype=np.float64).reshape(-1, len(CHANNELS), N_RESAMPLE)
        return (x, fkeep), (sig, skeep)


def fit_dev_synthetic(
    dev: Sequence[Array],
    dev_labels: Sequence[Shape],
    synthetic: Sequence[Array],
    synthetic_labels: Sequence[Shape],
    *,
    seed: int = DEFAULT_SEED,
    info: dict[str, Any] | None = None,
    cache: Features | None = None,
) -> object:
    """The ``dev+synthetic`` recipe on given traces (the build and the benchmark's CV)."""
    traces = [*dev, *synthetic]
    labels = [*dev_labels, *synthetic_labels]
    return _fit(traces, labels, seed, info, cache, params=DEFAULT_MODEL_PARAMS)


def _fit(
    traces: Sequence[Array],
    labels: Sequence[Shape],
    seed: int,
    info: dict[str, Any] | None,
    cache: Features | None,
    **options: Any,
) -> object:
    """``train_forest`` with a rocket head, features from ``cache``."""
    from yolo_robot.shapes.training import train_forest

    feats, sigs = (cache or Features()).of(traces)
    return train_forest(
        traces, labels, seed=seed, rocket=True, info=info, features=feats, signals=sigs, **options
    )


def fit_robot(
    dev: Sequence[Array],
    dev_labels: Sequence[Shape],
    *,
    seed: int = DEFAULT_SEED,
    info: dict[str, Any] | None = None,
    cache: Features | None = None,
) -> object:
    """The ``robot`` recipe (the robot model's) on given real traces: the forest and a
    rocket head of three kernel draws (``c'-3heads`` of scripts/shapes_recipes.py),
    ``training``'s parameters, no synthetic traces (the build and the CV)."""
    return _fit(dev, dev_labels, seed, info, cache, rocket_draws=ROBOT_ROCKET_DRAWS)


def robot_trainer(seed: int = DEFAULT_SEED) -> Callable[[Sequence[Array], Sequence[Shape]], object]:
    """A trainer for cross-validation: the ``robot`` recipe on the training folds."""
    cache = Features()

    def train(x: Sequence[Array], y: Sequence[Shape]) -> object:
        return fit_robot(x, y, seed=seed, cache=cache)

    return train


def synthetic_set(per_class: int, seed: int) -> tuple[list[Array], list[Shape]]:
    from yolo_robot.shapes import synth

    traces, labels = synth.dataset(per_class, np.random.default_rng(seed))
    return list(traces), list(labels)


def recipe_trainer(
    per_class: int = DEV_SYNTHETIC_PER_CLASS, seed: int = DEFAULT_SEED
) -> Callable[[Sequence[Array], Sequence[Shape]], object]:
    """A trainer for cross-validation: the shipped recipe on the training folds' traces."""
    sx, sy = synthetic_set(per_class, seed)
    cache = Features()

    def train(x: Sequence[Array], y: Sequence[Shape]) -> object:
        return fit_dev_synthetic(x, y, sx, sy, seed=seed, cache=cache)

    return train


def build(
    per_class: int | None = None,
    seed: int = DEFAULT_SEED,
    *,
    recipe: str = DEFAULT_RECIPE,
    shared: str | os.PathLike[str] | None = None,
) -> object:
    """Train the default recogniser with ``recipe`` (see the module docstring)."""
    if recipe not in RECIPES:
        raise ValueError(f"recipe {recipe!r} is not one of {', '.join(RECIPES)}")
    if recipe == "synthetic":
        from yolo_robot.shapes.training import train_forest

        n = DEFAULT_PER_CLASS if per_class is None else per_class
        traces, labels = synthetic_set(n, seed)
        return train_forest(
            traces,
            labels,
            seed=seed,
            params=DEFAULT_MODEL_PARAMS,
            rocket=True,
            info={
                "data": f"synthetic: {n} per shape, seed {seed}",
                "recipe": recipe,
                "attribution": SYNTHETIC_ATTRIBUTION,
            },
        )
    from yolo_robot.shapes.datasets import read_original

    path = dev_path(shared)
    if not path.is_file():
        raise FileNotFoundError(
            f"the {recipe} recipe needs the dev traces at {path} (the shared folder beside "
            "the repository; point --shared or YOLO_SHARED_DIR at another), or build "
            "with --recipe synthetic"
        )
    dev = read_original(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    if recipe == "robot":
        return fit_robot(
            [t.points for t in dev],
            [t.label for t in dev],
            seed=seed,
            info={
                "data": f"{len(dev)} dev traces (dev.txt, sha256 {digest[:16]}), no synthetic",
                "recipe": recipe,
                "attribution": ATTRIBUTION,
            },
        )
    n = DEV_SYNTHETIC_PER_CLASS if per_class is None else per_class
    sx, sy = synthetic_set(n, seed)
    info = {
        "data": (
            f"{len(dev)} dev traces (dev.txt, sha256 {digest[:16]}) + synthetic: "
            f"{n} per shape, seed {seed}"
        ),
        "recipe": recipe,
        "attribution": ATTRIBUTION,
    }
    return fit_dev_synthetic(
        [t.points for t in dev], [t.label for t in dev], sx, sy, seed=seed, info=info
    )


def main(argv: Sequence[str] | None = None) -> int:
    from yolo_robot.shapes.model import SHIPPED_MODELS

    models = Path(__file__).resolve().parent / "models"
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    ap.add_argument(
        "--model",
        choices=sorted(MODEL_RECIPES),
        default=None,
        help="a shipped model: its recipe, into its file in the package",
    )
    ap.add_argument("--out", type=Path, default=None, help="model file (default: the model's)")
    ap.add_argument("--recipe", choices=RECIPES, default=None)
    ap.add_argument("--shared", type=Path, default=None, help="the shared folder (../shared)")
    ap.add_argument(
        "--per-class",
        type=int,
        default=None,
        help=f"synthetic traces per shape (default {DEV_SYNTHETIC_PER_CLASS} with dev "
        f"traces, {DEFAULT_PER_CLASS} without)",
    )
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    args = ap.parse_args(argv)
    from yolo_robot.shapes.model import ForestRecognizer

    name = args.model or "gesture"
    recipe = args.recipe or MODEL_RECIPES[name]
    if args.out is None:
        args.out = models / SHIPPED_MODELS[name]
    try:
        model = build(args.per_class, args.seed, recipe=recipe, shared=args.shared)
    except FileNotFoundError as exc:
        print(f"build_default_model: {exc}", file=sys.stderr)
        return 2
    assert isinstance(model, ForestRecognizer)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    model.save(args.out)
    head = model.rocket.rocket.n_features if model.rocket is not None else 0
    print(
        f"wrote {args.out} ({args.out.stat().st_size // 1024} KB, "
        f"{model.forest.n_nodes} nodes, {head} rocket features; {model.info.get('data')})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
