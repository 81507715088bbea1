"""Rebuild the default shape model shipped in the package, from synthetic traces only.

    python -m yolo_robot.shapes.build_default_model [--out PATH] [--per-class N] [--seed S]

Needs the ``train`` extra (scikit-learn). Same seed and versions → the same model; no real
traces are involved, so the model can be distributed with the package.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = ["DEFAULT_PER_CLASS", "DEFAULT_SEED", "build", "main"]

DEFAULT_PER_CLASS = 1000
DEFAULT_SEED = 2026

#: Since format 2 the default model also has a rocket head (MiniRocket-style features +
#: ridge), averaged 50/50 with the forest: it transfers from synthetic to real traces better
#: than the forest alone (see docs/shapes.md).
#: Smaller than the cross-validated forest: the default model ships in the wheel.
DEFAULT_MODEL_PARAMS = {"n_estimators": 80, "max_depth": 12, "min_samples_leaf": 2}


def build(per_class: int = DEFAULT_PER_CLASS, seed: int = DEFAULT_SEED) -> object:
    """Train the default recogniser on ``per_class`` synthetic traces of each shape."""
    from yolo_robot.shapes import synth
    from yolo_robot.shapes.training import train_forest

    traces, labels = synth.dataset(per_class, np.random.default_rng(seed))
    return train_forest(
        traces,
        labels,
        seed=seed,
        params=DEFAULT_MODEL_PARAMS,
        rocket=True,
        info={"data": f"synthetic: {per_class} per shape, seed {seed}"},
    )


def main(argv: Sequence[str] | None = None) -> int:
    here = Path(__file__).resolve().parent / "models" / "default.npz"
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    ap.add_argument("--out", type=Path, default=here, help=f"model file (default: {here})")
    ap.add_argument("--per-class", type=int, default=DEFAULT_PER_CLASS)
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    args = ap.parse_args(argv)
    from yolo_robot.shapes.model import ForestRecognizer

    model = build(args.per_class, args.seed)
    assert isinstance(model, ForestRecognizer)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    model.save(args.out)
    head = model.rocket.rocket.n_features if model.rocket is not None else 0
    print(
        f"wrote {args.out} ({args.out.stat().st_size // 1024} KB, "
        f"{model.forest.n_nodes} nodes, {head} rocket features)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
