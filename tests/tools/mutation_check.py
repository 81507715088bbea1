"""Do the tests catch what they claim to? Break the code on purpose and watch them fail.

    .venv/bin/python tests/tools/mutation_check.py [--list] [NAME ...]

Each mutation replaces one snippet of ``src/`` in a temporary copy of the package (the work
tree is never touched), runs the tests that should catch it with ``PYTHONPATH`` pointing at
the copy, and reports whether they failed, as they must. Then the copy is thrown away.
Exit status 1 if a mutation survived (its tests passed) or a snippet is no longer in the
source (the mutation needs updating with the code). Tests that need ../shared skip without
it, so run this where the shared data is.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Mutation:
    name: str
    file: str  # relative to src/yolo_robot
    old: str
    new: str
    tests: tuple[str, ...]
    what: str


MUTATIONS = [
    Mutation(
        "proba-raises",
        "shapes/model.py",
        "        q = prepare(points)\n        if q is None:\n            return None\n        head",
        "        raise RuntimeError('broken model')\n        head",
        ("tests/shapes/test_shapes_robustness.py",),
        "ForestRecognizer.proba always raises",
    ),
    Mutation(
        "proba-raises-caught-error",
        "shapes/model.py",
        "        q = prepare(points)\n        if q is None:\n            return None\n        head",
        "        raise FloatingPointError('broken model')\n        head",
        ("tests/shapes/test_shapes_robustness.py",),
        "proba raises the one error classify catches: every answer is none",
    ),
    Mutation(
        "rocket-head-uniform",
        "shapes/rocket.py",
        "        s = self.scale * self.scores(signals)\n",
        "        s = 0.0 * self.scores(signals)\n",
        ("tests/shapes/test_shapes_robustness.py",),
        "the rocket head answers uniform probabilities (the cascade never trusts it)",
    ),
    Mutation(
        "no-subsampling-before-conversion",
        "shapes/geometry.py",
        "            points = points[:: n // (4 * MAX_POINTS) + 1]",
        "            pass",
        (
            "tests/shapes/test_shapes_robustness.py::"
            "test_a_python_list_of_millions_is_subsampled_before_conversion",
        ),
        "a list of millions of pairs is converted whole before subsampling",
    ),
    Mutation(
        "numeric-error-not-caught",
        "shapes/original.py",
        "        except FloatingPointError as exc:",
        "        except ZeroDivisionError as exc:",
        (
            "tests/shapes/test_shapes_robustness.py::"
            "test_a_numeric_error_is_logged_and_answered_none",
        ),
        "the original recogniser lets numpy's FloatingPointError escape",
    ),
    Mutation(
        "default-model-worse",
        "shapes/model.py",
        "        rocket=rocket,\n        rocket_weight=float(weight),",
        "        rocket=None,\n        rocket_weight=float(weight),",
        ("tests/shapes/test_shapes_default_accuracy.py",),
        "the default model loads without its rocket head (the forest alone scores less)",
    ),
    Mutation(
        "default-model-threshold",
        "shapes/model.py",
        '        threshold=float(meta.get("threshold", DEFAULT_THRESHOLD)),',
        '        threshold=float(meta.get("threshold", DEFAULT_THRESHOLD)) + 0.3,',
        ("tests/shapes/test_shapes_default_accuracy.py",),
        "the default model says none more often (threshold 0.6 instead of 0.3)",
    ),
    Mutation(
        "unit-drops-a-line",
        "apps/service.py",
        "RestartSec=3\n",
        "",
        ("tests/pi/test_robot_commands.py::test_unit_text",),
        "unit_text drops RestartSec=3",
    ),
    Mutation(
        "unit-wrong-stop-command",
        "apps/service.py",
        '    stop = [*spec.command, "stop-motors", *config]',
        '    stop = [*spec.command, "stop-motors"]',
        ("tests/pi/test_robot_commands.py::test_unit_text",),
        "ExecStopPost forgets the --config",
    ),
    Mutation(
        "move-ignores-reverse",
        "behaviors/motion.py",
        "        reverse = self.direction is Direction.REVERSE or (",
        "        reverse = False and (",
        ("tests/pi/test_pi_gpio.py::test_each_movement_reaches_the_pins_exactly",),
        "Move drives every direction forward",
    ),
    Mutation(
        "move-wrong-vector",
        "behaviors/motion.py",
        "        i = min(math.floor(frac * len(path) + 1e-9), len(path) - 1)",
        "        i = min(math.floor(frac * len(path) + 1e-9) + 1, len(path) - 1)",
        ("tests/pi/test_pi_gpio.py::test_each_movement_reaches_the_pins_exactly",),
        "Move drives each vector one slot early",
    ),
    Mutation(
        "echo-backwards",
        "behaviors/echo.py",
        "    return tuple(vectors)\n",
        "    return tuple((-x, -y) for x, y in reversed(vectors))\n",
        ("tests/api/test_echo.py::test_driven_path_matches_the_recorded_one",),
        "echo replays the child's path backwards (same figure, opposite direction)",
    ),
]


def run(m: Mutation, python: str) -> tuple[str, str]:
    """('caught' | 'SURVIVED' | 'STALE', detail)."""
    with tempfile.TemporaryDirectory(prefix="yolo-mutant-") as tmp:
        src = Path(tmp) / "src"
        shutil.copytree(REPO / "src", src, ignore=shutil.ignore_patterns("__pycache__"))
        target = src / "yolo_robot" / m.file
        text = target.read_text(encoding="utf-8")
        if text.count(m.old) != 1:
            return "STALE", f"snippet found {text.count(m.old)} times in {m.file}"
        target.write_text(text.replace(m.old, m.new), encoding="utf-8")
        env = {**os.environ, "PYTHONPATH": str(src), "PYTHONDONTWRITEBYTECODE": "1"}
        proc = subprocess.run(
            [python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *m.tests],
            cwd=REPO,
            env=env,
            capture_output=True,
            text=True,
            check=False,
        )
        lines = [ln for ln in proc.stdout.splitlines() if ln.strip()]
        failed = [ln for ln in lines if ln.startswith(("FAILED", "ERROR"))]
        summary = lines[-1] if lines else proc.stderr.strip()[-200:]
        if proc.returncode == 0:
            return "SURVIVED", summary
        if proc.returncode not in (1,):  # 1: tests failed; anything else: could not run
            return "STALE", f"pytest exit {proc.returncode}: {summary}"
        return "caught", (failed[0] if failed else summary)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("names", nargs="*", help="only these mutations (default: all)")
    ap.add_argument("--list", action="store_true", help="list the mutations and exit")
    args = ap.parse_args(argv)
    chosen = [m for m in MUTATIONS if not args.names or m.name in args.names]
    if args.list or not chosen:
        for m in MUTATIONS:
            print(f"{m.name:34s} {m.what}")
        return 0 if chosen else 2
    bad = 0
    for m in chosen:
        verdict, detail = run(m, sys.executable)
        bad += verdict != "caught"
        print(f"{verdict:8s} {m.name:34s} {m.what}\n         {detail}")
    print(f"\n{len(chosen) - bad} of {len(chosen)} mutations caught")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
