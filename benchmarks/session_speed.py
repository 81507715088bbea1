"""How fast the engine runs: a full story in virtual time, and a real-time run's CPU share.

    python benchmarks/session_speed.py [--realtime-seconds 20] [--character exuberant]
    python benchmarks/session_speed.py --ab OLD_SRC [--pairs 10] [--callgrind]

Prints the virtual-time speed as a multiple of real time (the whole 9-minute Exuberant
story with the football scenario), and for a real-time run at 50 Hz the CPU share of one
core and the control loop's lateness. Figures, not assertions: run it on the machine you
care about (a Raspberry Pi Zero 2 is several times slower than a laptop).

``--ab OLD_SRC`` compares the whole ``yolo-robot simulate`` process (imports, header, story,
log file; user + system CPU of it and its children) of this checkout's ``src`` with another
tree's (an older commit's ``src``, e.g. from ``git worktree add``), run by this Python in
pairs that alternate which goes first, so both see the same load; it prints each pair's
ratio (this / old) and their median. ``--callgrind`` adds one run of each under
``valgrind --tool=callgrind``: instruction counts, which a loaded machine does not change.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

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


#: This checkout's source tree (the "new" side of ``--ab``).
SRC = Path(__file__).resolve().parents[1] / "src"


def simulate_command(character: str, scenario: str, seed: int, log: Path) -> list[str]:
    """The story as a person runs it: the whole ``yolo-robot simulate`` process."""
    argv = ["yolo-robot", "simulate", "--character", character, "--scenario", scenario]
    argv += ["--seed", str(seed), "--log", str(log)]
    code = f"import sys; sys.argv = {argv!r}; from yolo_robot.apps.cli import main; main()"
    return [sys.executable, "-c", code]


def process_cpu(src: Path, character: str, scenario: str, seed: int) -> float:
    """User + system CPU seconds of one simulate process run from ``src`` (with children)."""
    with tempfile.TemporaryDirectory() as tmp:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(
            simulate_command(character, scenario, seed, Path(tmp) / "ab.jsonl"),
            env={**os.environ, "PYTHONPATH": str(src)},
            stdout=subprocess.DEVNULL,
            check=True,
        )
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def instructions(src: Path, character: str, scenario: str, seed: int) -> int:
    """Instructions of one simulate process under callgrind (the same on a loaded machine)."""
    with tempfile.TemporaryDirectory() as tmp:
        valgrind = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={tmp}/callgrind.out"]
        done = subprocess.run(
            [*valgrind, *simulate_command(character, scenario, seed, Path(tmp) / "ab.jsonl")],
            env={**os.environ, "PYTHONPATH": str(src), "PYTHONHASHSEED": "0"},
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
            check=True,
        )
    found = re.search(r"Collected : (\d+)", done.stderr)
    if found is None:
        raise SystemExit(f"no instruction count in callgrind's output:\n{done.stderr}")
    return int(found.group(1))


def run_ab(old: Path, args: argparse.Namespace) -> None:
    """The paired A/B of the whole process against ``old`` (see the module's docstring)."""
    story = (args.character, args.scenario, args.seed)
    for src in (old, SRC):  # once each first: the file cache warm for both
        process_cpu(src, *story)
    ratios = []
    for i in range(args.pairs):
        order = [(SRC, "new"), (old, "old")] if i % 2 else [(old, "old"), (SRC, "new")]
        cpu = {name: process_cpu(src, *story) for src, name in order}
        ratios.append(cpu["new"] / cpu["old"])
        print(
            f"pair {i + 1:2d}: old {cpu['old']:.3f} s, new {cpu['new']:.3f} s of CPU, "
            f"ratio {ratios[-1]:.3f}",
            flush=True,
        )
    print(
        f"A/B {args.character} + {args.scenario} seed {args.seed}, whole process (user + sys), "
        f"{SRC} against {old}: median ratio {statistics.median(ratios):.3f} over "
        f"{args.pairs} pairs (min {min(ratios):.3f}, max {max(ratios):.3f})"
    )
    if args.callgrind:
        n_old, n_new = instructions(old, *story), instructions(SRC, *story)
        print(
            f"callgrind: old {n_old / 1e6:,.0f} M, new {n_new / 1e6:,.0f} M instructions, "
            f"ratio {n_new / n_old:.3f}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--character", default="exuberant")
    ap.add_argument("--scenario", default="football")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--realtime-seconds", type=float, default=20.0)
    ap.add_argument("--ab", type=Path, metavar="OLD_SRC", help="compare with this source tree")
    ap.add_argument("--pairs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=3, help="the A/B's story seed")
    ap.add_argument("--callgrind", action="store_true", help="the A/B's instruction counts too")
    args = ap.parse_args()
    if args.ab is not None:
        run_ab(args.ab, args)
        return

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
