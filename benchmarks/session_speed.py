"""How fast the engine runs: a full story in virtual time, and a real-time run's CPU share.

    python benchmarks/session_speed.py [--realtime-seconds 20] [--character exuberant]

Prints the virtual-time speed as a multiple of real time (the whole 9-minute Exuberant
story with the football scenario), and for a real-time run at 50 Hz the CPU share of one
core and the control loop's lateness. Figures, not assertions: run it on the machine you
care about (a Raspberry Pi Zero 2 is several times slower than a laptop).
"""

from __future__ import annotations

import argparse
import statistics
import time

from yolo_robot.characters import find_character
from yolo_robot.clock import Clock, RealClock, VirtualClock
from yolo_robot.launch import SessionSpec, build_session
from yolo_robot.scenario import find_scenario
from yolo_robot.session import Session
from yolo_robot.shapes import load_recognizer


def story_session(
    character: str, scenario: str, clock: Clock, seed: int, max_seconds: float | None
) -> Session:
    """The character's story with the scenario's child, built as every session is."""
    return build_session(
        SessionSpec(
            find_character(character),
            scenario=find_scenario(scenario),
            clock=clock,
            recognizer=load_recognizer(),
            seed=seed,
            max_seconds=max_seconds,
        )
    )


def run_virtual(character: str, scenario: str, seed: int) -> tuple[float, float, int]:
    session = story_session(character, scenario, VirtualClock(), seed, None)
    t0 = time.perf_counter()
    result = session.run()
    return time.perf_counter() - t0, result.seconds, result.ticks


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--character", default="exuberant")
    ap.add_argument("--scenario", default="football")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--realtime-seconds", type=float, default=20.0)
    args = ap.parse_args()

    walls = []
    for i in range(args.repeats):
        wall, story, ticks = run_virtual(args.character, args.scenario, seed=i)
        walls.append(wall)
    med = statistics.median(walls)
    print(
        f"virtual time: {args.character} + {args.scenario}: {story:.1f} s of session "
        f"({ticks} ticks at 50 Hz) in {med * 1000:.0f} ms median of {args.repeats} "
        f"(min {min(walls) * 1000:.0f} ms) = {story / med:,.0f}x real time, "
        f"{med / ticks * 1e6:.1f} µs per tick"
    )

    session = story_session(args.character, args.scenario, RealClock(), 1, args.realtime_seconds)
    r = session.run()
    t = r.timing
    print(
        f"real time at 50 Hz for {args.realtime_seconds:g} s: {t.ticks} ticks, "
        f"CPU {100 * t.cpu_share:.2f} % of one core, lateness p50 {t.p50_late_ms:.2f} ms, "
        f"p99 {t.p99_late_ms:.2f} ms, max {t.max_late_ms:.2f} ms, skipped ticks {t.skipped}"
    )


if __name__ == "__main__":
    main()
