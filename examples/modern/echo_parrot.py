"""A parrot: in the rising action it answers every movement with the child's own path.

``echo`` replays the path the child just made while holding the robot, smoothed and at the
robot's speed; in the climax it contrasts with canned shapes instead.

Run it:  python examples/modern/echo_parrot.py
"""

from __future__ import annotations

from yolo_robot import (
    Blink,
    Character,
    CreativityProfile,
    GeneralProfile,
    Move,
    PhaseProfile,
    Shape,
    Technique,
    every,
    simulate,
)

GREEN = (0.1, 0.9, 0.3)

parrot = Character(
    "Parrot",
    general=GeneralProfile(
        hello=Blink("ease_in", GREEN, "medium", 2, 1.5),
        puppeteer=Blink("instant", "white", "high", 0, 1.0),
        idle=Blink("ease_in_out", GREEN, "low", 1, 3.0),
    ),
    creativity=CreativityProfile(
        rising_action=PhaseProfile(
            2.0,
            Technique.MIRROR,
            every(
                Move("echo", 40, "forward", 1, 4.0) + Blink("ease_in_out", GREEN, "high", 1, 4.0)
            ),
        ),
        climax=PhaseProfile(
            2.0,
            Technique.CONTRAST,
            {
                Shape.SPIKES: Move("spikes", 80, "forward", 3, 1.5),
                Shape.LOOPS: Move("loops", 60, "forward", 2, 2.0),
                Shape.STRAIGHT: Move("echo", 60, "alternating", 2, 2.0),
            },
        ),
        falling_action=PhaseProfile(
            1.0, Technique.MIRROR, every(Move("echo", 25, "reverse", 1, 4.0))
        ),
    ),
)

if __name__ == "__main__":
    ran = simulate(parrot, "football", seed=2, quiet=False)
    print(f"{parrot.name}: {ran.result.reason} after {ran.result.seconds:.0f} s")
