"""How long the default recogniser takes on huge paths (the robustness tests check answers).

    .venv/bin/python benchmarks/shapes_huge_paths.py [--repeats 5]

A 2-million-point numpy array (three loops), a Python list of a million pairs (a circle)
and, for scale, a 2048-point path: the median and worst of ``--repeats`` classifications
each. ``geometry.clean`` subsamples before anything else, so the huge ones cost a strided
copy (the array) or a slice (the list) more than the small one. Figures, never asserted.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable, Sequence

import numpy as np

from yolo_robot.shapes import load_recognizer


def cases() -> dict[str, Callable[[], object]]:
    t = np.linspace(0, 6 * math.pi, 2_000_000)
    loops = np.stack([t * 40 - 300 * np.sin(t), -300 * np.cos(t)], axis=1)
    a = 2 * math.pi / 1_000_000
    circle = [(500 * math.cos(a * i), 500 * math.sin(a * i)) for i in range(1_000_000)]
    small = loops[:: len(loops) // 2048][:2048].copy()
    return {
        "2,000,000-point array (loops)": lambda: loops,
        "1,000,000-pair list (circle)": lambda: circle,
        "2048-point array (loops)": lambda: small,
    }


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    rec = load_recognizer()
    print(f"{'path':34s} {'answer':>16s} {'median':>10s} {'worst':>10s}")
    for name, make in cases().items():
        pts = make()
        times: list[float] = []
        answer = ""
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            r = rec.classify(pts)  # type: ignore[arg-type]
            times.append((time.perf_counter() - t0) * 1e3)
            answer = f"{r.shape.value} {r.confidence:.2f}"
        print(f"{name:34s} {answer:>16s} {statistics.median(times):7.1f} ms {max(times):7.1f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
