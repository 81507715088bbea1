"""Mickey (spec §7) built in Python with the modern API: the same character as mickey.toml.

Run it to play a simulated football story:  python examples/modern/mickey.py
"""

from __future__ import annotations

from yolo_robot import (
    Blink,
    Character,
    CreativityProfile,
    GeneralProfile,
    Move,
    PhaseProfile,
    SocialProfile,
    Technique,
    every,
    simulate,
)

RED = "red"

loops = Move("loops", 30, "forward", 2, 1.5) + Blink("ease_in_out", RED, "high", 1, 3.0)

mickey = Character(
    "Mickey",
    general=GeneralProfile(
        hello=Blink("ease_in", RED, "high", 3, 2.0),
        goodbye=Blink("ease_out", RED, "high", 3, 2.0),
        puppeteer=Blink("instant", RED, "high", 0, 1.0),  # 0 repetitions: while held
        idle=Blink("ease_in_out", RED, "high", 1, 2.0),
        minimum_touch_seconds=1.0,
    ),
    social=SocialProfile(
        attention=Blink("ease_in_out", RED, "high", 3, 3.0),
        attention_delay=30.0,
        behaviors=(
            Blink("ease_in_out", RED, "high", 1, 4.5) + Move("circle", 90, "forward", 3, 1.5),
            Blink("ease_in_out", RED, "high", 1, 3.0),
        ),
    ),
    creativity=CreativityProfile(
        rising_action=PhaseProfile(3.1, Technique.MIRROR, every(loops)),
        climax=PhaseProfile(5.1, Technique.CONTRAST, every(loops)),
        falling_action=PhaseProfile(3.1, Technique.MIRROR, every(loops)),
    ),
)

if __name__ == "__main__":
    ran = simulate(mickey, "football", seed=1, quiet=False)
    print(f"{mickey.name}: {ran.result.reason} after {ran.result.seconds:.0f} s")
