"""What the panel adds to each tick: publishing the state, and spelling it for a page.

    python benchmarks/panel_publish.py [--ticks 20000] [--rounds 7]

A stepped panel (its clock stands still, so the loop is idle) publishes the state of its
session as a tick does (`SessionRunner.publish`), first with nobody reading, then with a
page reading each state (the JSON frame is built). Prints the median microseconds per tick
of each; the loop's period at 50 Hz is 20 000 us. Figures, not assertions.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

from yolo_robot.clock import ManualTime
from yolo_robot.web.controller import PanelController


def per_call_us(work: Callable[[], object], calls: int, rounds: int) -> float:
    times = []
    for _ in range(rounds):
        began = time.perf_counter()
        for _ in range(calls):
            work()
        times.append((time.perf_counter() - began) / calls * 1e6)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=20000)
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    wall = ManualTime()
    panel = PanelController("exuberant", seed=7, wall=wall)
    panel.start()
    try:
        wall.advance(0.2)  # a few ticks, so the session has a state to show
        time.sleep(0.2)
        runner = panel.runner
        unread = per_call_us(runner.publish, args.ticks, args.rounds)

        def read() -> None:
            runner.publish()
            panel.snapshot()

        spelled = per_call_us(read, args.ticks // 10, args.rounds)
    finally:
        panel.shutdown()
    print(f"publish a tick's state, nobody reading: {unread:.1f} us")
    print(f"publish and spell it for a page:        {spelled:.1f} us")


if __name__ == "__main__":
    main()
