"""End-to-end gesture benchmark: does the robot answer the shape the child drew?

    .venv/bin/python benchmarks/gestures.py [--per-shape 30] [--seed 1] [--dev-model]
                                            [--model robot|gesture|FILE ...]

Plays hand-like gestures of all seven shapes through the real session (a scenario with
``points`` drags on the simulated body, as ``yolo-robot simulate`` does), and reads the shape
the robot answers after each release (the planner's ``shape`` right after the
``touch_end``: what a creativity response mirrors). Prints the answered-as-drawn rate
(overall, for gestures of 2 s or more, and below 2 s) and the confusion matrix for:

* the original windows (``recognition = "windows"``: 3 s windows + the rest) and gesture
  recognition (the default), with the default model;
* with ``--dev-model`` also a model trained like the default but on the dev traces
  plus synthetic ones (needs ``../shared`` and the ``train`` extra), or ``--model FILE``.

The generator below is this benchmark's own (not :mod:`yolo_robot.shapes.synth`, which
trains the default model): clear drawings of each shape by a hand, varied in size
(300-2000 counts across), duration (1.8-7 s), rotation, proportions, wobble and the delay
between the hand stopping and the release (0.1-0.6 s). Seed 1 was used while developing;
report figures from another seed.
"""

from __future__ import annotations

import argparse
import itertools
import math
import random
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.characters import Character, load_character_text
from yolo_robot.events import EventType
from yolo_robot.launch import SessionSpec, build_session
from yolo_robot.planner import Decision, GestureLimits
from yolo_robot.scenario import parse_scenario
from yolo_robot.session import Session
from yolo_robot.shapes.base import Recognizer
from yolo_robot.vocab import Shape

Pts = list[tuple[float, float]]

#: A character whose story outlasts a batch of gestures and answers every shape.
CHARACTER = """
name = "Bench"
[general]
minimum_touch_seconds = 0.5
[general.hello]
blink = { kind = "instant", color = "green", repetitions = 1, seconds = 0.5 }
[creativity.rising_action]
minutes = 60.0
technique = "mirror"
[creativity.rising_action.responses.every]
blink = { kind = "instant", color = "blue", repetitions = 1, seconds = 0.5 }
[creativity.climax]
minutes = 1.0
technique = "mirror"
[creativity.falling_action]
minutes = 1.0
technique = "mirror"
"""


# -- the hand ---------------------------------------------------------------------------------
def _polyline(verts: Sequence[tuple[float, float]], per: int = 30) -> Pts:
    out: Pts = []
    for (x0, y0), (x1, y1) in itertools.pairwise(verts):
        for k in range(per):
            f = k / per
            out.append((x0 + (x1 - x0) * f, y0 + (y1 - y0) * f))
    out.append(verts[-1])
    return out


def _spikes(r: random.Random) -> Pts:
    n = r.randint(3, 6)  # strokes
    amp = r.uniform(0.4, 1.2)
    verts = [(0.0, 0.0)]
    for i in range(n):
        x = verts[-1][0] + r.uniform(0.5, 1.1)
        y = (amp if i % 2 == 0 else 0.0) * r.uniform(0.8, 1.2)
        verts.append((x, y))
    return _polyline(verts)


def _curved(r: random.Random) -> Pts:
    kind = r.random()
    if kind < 0.5:  # one arc
        turn = math.radians(r.uniform(70, 200))
        a0 = r.uniform(0, 2 * math.pi)
        return [(math.cos(a0 + turn * k / 80), math.sin(a0 + turn * k / 80)) for k in range(81)]
    if kind < 0.8:  # an S: two arcs turning opposite ways
        t1, t2 = math.radians(r.uniform(80, 170)), math.radians(r.uniform(80, 170))
        pts: Pts = [(0.0, 0.0)]
        heading = 0.0
        for k in range(120):
            heading += (t1 / 60) if k < 60 else (-t2 / 60)
            x, y = pts[-1]
            pts.append((x + math.cos(heading) * 0.03, y + math.sin(heading) * 0.03))
        return pts
    periods = r.uniform(1.0, 1.6)  # a wave
    amp = r.uniform(0.15, 0.35)
    return [(k / 100, amp * math.sin(2 * math.pi * periods * k / 100)) for k in range(101)]


def _loops(r: random.Random) -> Pts:
    curls = r.randint(2, 4)
    drift = r.uniform(0.25, 0.7)
    squash = r.uniform(0.7, 1.2)
    n = 90 * curls
    pts: Pts = []
    for k in range(n + 1):
        t = 2 * math.pi * curls * k / n
        rad = 1.0 + 0.15 * math.sin(t / curls * 1.7)
        pts.append((drift * t - rad * math.sin(t), -rad * math.cos(t) * squash))
    return pts


def _straight(r: random.Random) -> Pts:
    bow = r.uniform(-0.04, 0.04)
    return [(k / 60, bow * math.sin(math.pi * k / 60)) for k in range(61)]


def _rect(r: random.Random) -> Pts:
    w, h = 1.0, r.uniform(0.45, 1.0)
    kind = r.random()
    if kind < 0.5:  # a closed rectangle, often overshooting its start a little
        over = r.uniform(0.0, 0.25) * w
        verts = [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0), (over, 0.0)]
    elif kind < 0.8:  # a U / C bracket
        verts = [(0.0, h), (0.0, 0.0), (w, 0.0), (w, h)]
    else:  # battlements: the robot's own square wave
        verts = [(0.0, 0.0)]
        for _i in range(r.randint(2, 3)):
            x = verts[-1][0]
            verts += [(x, h), (x + w / 2, h), (x + w / 2, 0.0), (x + w, 0.0)]
    return _polyline(verts)


def _circle(r: random.Random) -> Pts:
    turn = math.radians(r.uniform(345, 380))
    a0 = r.uniform(0, 2 * math.pi)
    return [(math.cos(a0 + turn * k / 90), math.sin(a0 + turn * k / 90)) for k in range(91)]


def _forward_and_back(r: random.Random) -> Pts:
    reps = r.choice([1, 1, 2, 2, 3])
    verts = [(0.0, 0.0)]
    for _ in range(reps):
        off = r.uniform(-0.03, 0.03)
        verts += [(r.uniform(0.9, 1.05), off), (r.uniform(-0.05, 0.1), off)]
    return _polyline(verts)


DRAW: dict[Shape, Callable[[random.Random], Pts]] = {
    Shape.SPIKES: _spikes,
    Shape.CURVED: _curved,
    Shape.LOOPS: _loops,
    Shape.STRAIGHT: _straight,
    Shape.RECT: _rect,
    Shape.CIRCLE: _circle,
    Shape.FORWARD_AND_BACK: _forward_and_back,
}


@dataclass(frozen=True)
class Gesture:
    shape: Shape
    points: Pts  # sensor counts, from (0, 0)
    seconds: float  # how long the hand moves
    lead: float  # hold → first motion
    release_delay: float  # hand stops → release


def hand(shape: Shape, r: random.Random) -> Gesture:
    """A hand's drawing of ``shape``: proportions, wobble, rotation, size, timing."""
    pts = DRAW[shape](r)
    # proportions: stretch along a random axis
    stretch, axis = r.uniform(0.75, 1.3), r.uniform(0, math.pi)
    ca, sa = math.cos(axis), math.sin(axis)
    out: Pts = []
    for x, y in pts:
        u, v = x * ca + y * sa, -x * sa + y * ca
        u *= stretch
        out.append((u * ca - v * sa, u * sa + v * ca))
    xs, ys = [p[0] for p in out], [p[1] for p in out]
    ext = max(max(xs) - min(xs), max(ys) - min(ys)) or 1.0
    # wobble: two slow waves across the path plus a little tremor (fractions of the size)
    w1, w2 = r.uniform(0.0, 0.03), r.uniform(0.0, 0.015)
    f1, f2, p1, p2 = r.uniform(1, 3), r.uniform(4, 9), r.uniform(0, 6), r.uniform(0, 6)
    n = len(out)
    wob: Pts = []
    for k, (x, y) in enumerate(out):
        s = k / max(1, n - 1)
        dx = ext * (w1 * math.sin(2 * math.pi * f1 * s + p1) + r.gauss(0, 0.003))
        dy = ext * (w2 * math.sin(2 * math.pi * f2 * s + p2) + r.gauss(0, 0.003))
        wob.append((x + dx, y + dy))
    size = r.uniform(300, 2000)
    rot = r.uniform(-math.pi, math.pi)
    c, s_ = math.cos(rot), math.sin(rot)
    k = size / ext
    x0, y0 = wob[0]
    final = [
        (round(((x - x0) * c - (y - y0) * s_) * k), round(((x - x0) * s_ + (y - y0) * c) * k))
        for x, y in wob
    ]
    return Gesture(
        shape,
        final,
        seconds=r.uniform(1.8, 7.0),
        lead=r.uniform(0.05, 0.3),
        release_delay=r.uniform(0.1, 0.6),
    )


# -- through the session ---------------------------------------------------------------------
GAP = 6.0  # seconds between a release and the next hold


def scenario_of(gestures: Sequence[Gesture]) -> dict[str, Any]:
    actions: list[dict[str, Any]] = []
    t = 1.0
    for g in gestures:
        actions.append({"at": round(t, 3), "do": "hold"})
        actions.append(
            {
                "at": round(t + g.lead, 3),
                "do": "drag",
                "points": [list(p) for p in g.points],
                "seconds": round(g.seconds, 3),
            }
        )
        t_release = t + g.lead + g.seconds + g.release_delay
        actions.append({"at": round(t_release, 3), "do": "release"})
        t = t_release + GAP
    return {"name": "gestures", "actions": actions}


def answers(
    character: Character,
    gestures: Sequence[Gesture],
    recognizer: Recognizer,
    recognition: str,
    seed: int,
    limits: GestureLimits | None = None,
) -> list[tuple[Shape, float]]:
    """The shape the robot answers after each gesture's release, in order, and the
    confidence of the gesture's recognition (0 when none was logged)."""
    sc = parse_scenario(scenario_of(gestures), "gestures.toml")
    world = SimWorld(sc.child_actions(random.Random(seed)))
    session = build_session(
        SessionSpec(
            character,
            body=SimBody(world),
            recognizer=recognizer,
            seed=seed,
            max_seconds=sc.last_time + 1.0,
            recognition=recognition,
        )
    )
    if limits is not None:
        session.planner.gesture_limits = limits
    got: list[tuple[Shape, float]] = []

    def after_tick(s: Session, d: Decision) -> None:
        if any(e.type == EventType.TOUCH_END for e in d.events):
            conf = [
                float(e.fields["confidence"])
                for e in d.events
                if e.type == EventType.SHAPE and e.fields.get("window") == "gesture"
            ]
            got.append((s.planner.shape, conf[0] if conf else 0.0))

    session.tick_listeners.append(after_tick)
    session.run()
    if len(got) != len(gestures):
        raise RuntimeError(f"{len(got)} releases for {len(gestures)} gestures")
    return got


def run(
    gestures: Sequence[Gesture],
    recognizer: Recognizer,
    recognition: str,
    seed: int,
    limits: GestureLimits | None = None,
) -> list[tuple[Shape, float]]:
    character = load_character_text(CHARACTER, "bench.toml")
    out: list[tuple[Shape, float]] = []
    for i in range(0, len(gestures), 35):  # a batch per session keeps each story short
        batch = gestures[i : i + 35]
        out += answers(character, batch, recognizer, recognition, seed + i, limits)
    return out


def calibrate(gestures: Sequence[Gesture], recognizer: Recognizer, seed: int) -> None:
    """Answered-as-drawn, wrong and none for confidence thresholds (docs/shapes.md)."""
    limits = GestureLimits(min_confidence=0.0)
    got = run(gestures, recognizer, "gesture", seed, limits)
    print("min_confidence  as drawn   wrong    none   (gesture recognition, default model)")
    for th in (0.0, 0.3, 0.4, 0.5, 0.6, 0.7):
        right = wrong = 0
        for g, (shape, conf) in zip(gestures, got, strict=True):
            if shape is Shape.NONE or conf < th:
                continue
            right += shape is g.shape
            wrong += shape is not g.shape
        n = len(gestures)
        print(
            f"{th:14.1f}  {100 * right / n:6.1f} %  {100 * wrong / n:5.1f} %  "
            f"{100 * (n - right - wrong) / n:5.1f} %"
        )


def report(name: str, gestures: Sequence[Gesture], got: Sequence[Shape]) -> dict[str, float]:
    def rate(sel: Callable[[Gesture], bool]) -> tuple[float, int]:
        pairs = [(g, a) for g, a in zip(gestures, got, strict=True) if sel(g)]
        ok = sum(g.shape is a for g, a in pairs)
        return (100.0 * ok / len(pairs) if pairs else float("nan")), len(pairs)

    overall, n = rate(lambda g: True)
    long_, nl = rate(lambda g: g.seconds >= 2.0)
    short, ns = rate(lambda g: g.seconds < 2.0)
    none = 100.0 * sum(a is Shape.NONE for a in got) / len(got)
    print(
        f"{name:<44} {overall:5.1f} % of {n}   ≥2 s {long_:5.1f} % of {nl}   "
        f"<2 s {short:5.1f} % of {ns}   none {none:4.1f} %"
    )
    return {"overall": overall, "long": long_, "short": short, "none": none}


def confusion(gestures: Sequence[Gesture], got: Sequence[Shape]) -> None:
    cols = [*Shape.drawable(), Shape.NONE]
    short = {s: s.value[:8] for s in cols}
    short[Shape.FORWARD_AND_BACK] = "fwd_back"
    print("  drawn \\ answered " + "".join(f"{short[c]:>9}" for c in cols))
    for s in Shape.drawable():
        row = [a for g, a in zip(gestures, got, strict=True) if g.shape is s]
        print(f"  {short[s]:<17}" + "".join(f"{row.count(c):>9}" for c in cols))


def dev_model(seed: int) -> Recognizer:
    from yolo_robot.shapes.build_default_model import build

    return build(recipe="dev+synthetic", seed=seed)  # type: ignore[return-value]


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    ap.add_argument("--per-shape", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--model",
        action="append",
        default=[],
        metavar="robot|gesture|FILE",
        help="another model to compare: a shipped one by name, or a file (repeatable)",
    )
    ap.add_argument(
        "--dev-model", action="store_true", help="also a model trained on dev + synthetic"
    )
    ap.add_argument(
        "--synthetic-model",
        action="store_true",
        help="also the synthetic-only recipe (the default model before dev traces)",
    )
    ap.add_argument("--no-matrix", action="store_true")
    ap.add_argument(
        "--calibrate", action="store_true", help="print the confidence-threshold table only"
    )
    args = ap.parse_args(argv)
    from yolo_robot.shapes import load_recognizer

    r = random.Random(args.seed)
    gestures = [hand(s, r) for _ in range(args.per_shape) for s in Shape.drawable()]
    models: dict[str, Recognizer] = {"gesture model (the default)": load_recognizer("gesture")}
    if args.synthetic_model:
        from yolo_robot.shapes.build_default_model import build

        models["synthetic-only model"] = build(recipe="synthetic")  # type: ignore[assignment]
    if args.dev_model:
        models["dev-trained model (dev + synthetic)"] = dev_model(2026)
    for name in args.model:
        models[f"{name} model" if "/" not in name else name] = load_recognizer(name)
    if args.calibrate:
        calibrate(gestures, models["gesture model (the default)"], args.seed)
        return 0
    secs = [g.seconds for g in gestures]
    print(
        f"{len(gestures)} gestures ({args.per_shape} per shape), seed {args.seed}; "
        f"hand moving {min(secs):.1f}-{max(secs):.1f} s"
    )
    for mname, rec in models.items():
        for mode in ("windows", "gesture"):
            t0 = time.perf_counter()
            got = [a for a, _ in run(gestures, rec, mode, args.seed)]
            name = f"{mode:<8} {mname}"
            report(name, gestures, got)
            if not args.no_matrix:
                confusion(gestures, got)
                print(f"  ({time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
