"""Hooks for a study: time-stamp touches, shapes, phases and answers as the story goes.

Run it:  python examples/modern/study_hooks.py
"""

from __future__ import annotations

from collections import Counter

from yolo_robot import HookEvent, Hooks, find_character, simulate

hooks = Hooks()
counts: Counter[str] = Counter()


@hooks.touch_start
def touched(event: HookEvent) -> None:
    counts["touches"] += 1


@hooks.touch_end
def released(event: HookEvent) -> None:
    print(f"{event.t:7.2f} s  the child let go after {event['duration']:.1f} s")


@hooks.shape_recognised
def shape(event: HookEvent) -> None:
    counts[f"shape {event['shape']}"] += 1


@hooks.phase_change
def phase(event: HookEvent) -> None:
    print(f"{event.t:7.2f} s  === {event['phase']} ===")


@hooks.behavior_start
def answer(event: HookEvent) -> None:
    if event["role"] in ("social", "creativity"):
        counts[event["role"]] += 1
        print(f"{event.t:7.2f} s  answers with {event.behavior.name}")


@hooks.behavior_end
def finished(event: HookEvent) -> None:
    counts[f"ended {event['outcome']}"] += 1


if __name__ == "__main__":
    simulate(find_character("exuberant"), "football", seed=4, hooks=hooks)
    for key, n in sorted(counts.items()):
        print(f"{key:24s} {n}")
