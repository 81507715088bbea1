"""How long ``yolo-robot --help`` spends importing, and whether it imports the engine.

Run: ``.venv/bin/python benchmarks/cli_import.py [--runs 7] [--src DIR ...]``. Prints, for
each source tree (default: this checkout's ``src``; give an older one's to compare, the
runs are interleaved so that both see the same load), the median over the runs of the
summed import time (``python -X importtime``) and of the ``yolo_robot`` modules alone,
and the engine modules it imported (there should be none).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

ENGINE = ("yolo_robot.planner", "yolo_robot.session", "yolo_robot.behaviors", "numpy")


SRC = Path(__file__).resolve().parents[1] / "src"


def one_run(src: Path) -> tuple[float, float, set[str]]:
    done = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "yolo_robot.apps.cli", "--help"],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONPATH": str(src)},
    )
    total = ours = 0.0
    names: set[str] = set()
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        self_us, _cumulative, name = line[len("import time:") :].split("|")
        name = name.strip()
        names.add(name)
        total += int(self_us) / 1000
        if name.startswith("yolo_robot"):
            ours += int(self_us) / 1000
    return total, ours, names


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--src", type=Path, action="append", default=None)
    args = parser.parse_args()
    trees: list[Path] = args.src or [SRC]
    totals: dict[Path, list[float]] = {t: [] for t in trees}
    ours: dict[Path, list[float]] = {t: [] for t in trees}
    names: dict[Path, set[str]] = {t: set() for t in trees}
    for _ in range(args.runs):
        for tree in trees:
            total, own, seen = one_run(tree)
            totals[tree].append(total)
            ours[tree].append(own)
            names[tree] |= seen
    print(f"yolo-robot --help, {args.runs} runs each (noisy on a shared machine; medians):")
    for tree in trees:
        engine = sorted(n for n in names[tree] if n.startswith(ENGINE))
        print(f"{tree}:")
        print(f"  all imports      {statistics.median(totals[tree]):7.1f} ms")
        print(f"  yolo_robot.*     {statistics.median(ours[tree]):7.1f} ms")
        print(f"  modules imported {len(names[tree])}")
        print(f"  engine modules   {', '.join(engine) if engine else 'none'}")


if __name__ == "__main__":
    main()
