"""How faithfully ``echo`` replays real children's movements, on the simulated body.

    python benchmarks/echo_fidelity.py [--traces ../shared/data/yolo-traces/dev.txt]
                                       [--speed 40] [--seconds 6] [--limit 0]

Each recorded trace of the original study becomes a simulated drag (3 s, the paper's
window); the robot then answers with ``echo`` and its driven trail is compared with the
path its sensor recorded, up to position and size (``behaviors.echo.shape_distance``).
Prints the median, 90th percentile and worst distance per shape, as a fraction of the
figure's size. Figures, not assertions: the real traces stay outside the project.
"""

from __future__ import annotations

import argparse
import statistics
from collections import defaultdict
from pathlib import Path
from typing import Any

from yolo_robot import (
    Character,
    CreativityProfile,
    HookEvent,
    Hooks,
    Move,
    PhaseProfile,
    Shape,
    Technique,
    every,
    simulate,
)
from yolo_robot.behaviors.echo import shape_distance
from yolo_robot.body.sim import COUNTS_PER_METRE
from yolo_robot.scenario import parse_scenario
from yolo_robot.shapes.base import Point, Recognition
from yolo_robot.shapes.datasets import read_traces

DEFAULT_TRACES = Path(__file__).resolve().parents[1].parent / "shared/data/yolo-traces/dev.txt"


class Always:
    def classify(self, points: object) -> Recognition:
        return Recognition(Shape.LOOPS, 1.0)


def replay(points: list[Point], speed: float, seconds: float) -> tuple[float, float]:
    character = Character(
        "Echo",
        creativity=CreativityProfile(
            rising_action=PhaseProfile(
                5, Technique.MIRROR, every(Move("echo", speed, "forward", 1, seconds))
            )
        ),
    )
    x0, y0 = points[0]
    rel = [[x - x0, y - y0] for x, y in points]
    scenario = parse_scenario(
        {
            "actions": [
                {"at": 1.0, "do": "hold"},
                {"at": 1.2, "do": "drag", "points": rel, "seconds": 3.0},
                {"at": 4.5, "do": "release"},
            ]
        }
    )
    got: dict[str, Any] = {}
    hooks = Hooks(strict=True)

    @hooks.behavior_start
    def started(event: HookEvent) -> None:
        if event["role"] == "creativity":
            got["start"], got["path"] = event.t, list(event.session.planner.last_path)

    @hooks.behavior_end
    def ended(event: HookEvent) -> None:
        if event["role"] == "creativity":
            got["end"] = event.t

    ran = simulate(character, scenario, seed=1, hooks=hooks, recognizer=Always())
    if "start" not in got:
        return (float("inf"), float("inf"))
    trail = [
        (x * COUNTS_PER_METRE, y * COUNTS_PER_METRE)
        for t, x, y in ran.world.trail
        if got["start"] - 0.03 <= t <= got["end"] + 0.03
    ]
    return shape_distance(got["path"], trail)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--traces", type=Path, default=DEFAULT_TRACES)
    ap.add_argument("--speed", type=float, default=40.0)
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--limit", type=int, default=0, help="only the first N traces (0 = all)")
    args = ap.parse_args()
    traces = read_traces(args.traces)
    if args.limit:
        traces = traces[: args.limit]
    by_label: dict[str, list[tuple[float, float]]] = defaultdict(list)
    for trace in traces:
        pts = [(float(x), float(y)) for x, y in trace.points.tolist()]
        by_label[trace.label.value].append(replay(pts, args.speed, args.seconds))
    print(f"echo at {args.speed:g} % over {args.seconds:g} s, {len(traces)} traces")
    print(f"{'shape':10s} {'n':>4s}  {'max: median':>11s} {'p90':>6s} {'worst':>6s}   mean: median")
    everything: list[tuple[float, float]] = []
    for label in sorted(by_label):
        rows = by_label[label]
        everything += rows
        worst = sorted(h for h, _ in rows)
        p90 = worst[min(len(worst) - 1, int(0.9 * len(worst)))]
        print(
            f"{label:10s} {len(rows):4d}  {statistics.median(worst):11.3f} {p90:6.3f} "
            f"{worst[-1]:6.3f}   {statistics.median(m for _, m in rows):.3f}"
        )
    hs = sorted(h for h, _ in everything)
    print(
        f"{'all':10s} {len(hs):4d}  {statistics.median(hs):11.3f} "
        f"{hs[min(len(hs) - 1, int(0.9 * len(hs)))]:6.3f} {hs[-1]:6.3f}   "
        f"{statistics.median(m for _, m in everything):.3f}"
    )


if __name__ == "__main__":
    main()
