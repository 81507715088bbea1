"""The first five minutes, measured: of 12 drawn shapes (a circle, a zig-zag, a rectangle
and a loop, three each, 3.5 s each, as the page sends a pointer's drawing), how many are
recognised as drawn and how many get a shape answer (mirror or contrast), read from each
session's own log. Runs the panel's real session in stepped virtual time (the same player
as tests/web/test_web_first_play.py), for several seeds and characters:

    .venv/bin/python benchmarks/first_play.py [--seeds 10] [--character sunny exuberant]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.web.test_web_first_play import ORDER, answers, play_twelve

from yolo_robot import DEFAULT_CHARACTER


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--character", nargs="+", default=[DEFAULT_CHARACTER, "exuberant"])
    args = ap.parse_args()
    for name in args.character:
        shaped_all, drawn_all = [], []
        for seed in range(1, args.seeds + 1):
            with tempfile.TemporaryDirectory() as folder:
                got = answers(play_twelve(seed, Path(folder), name))
            drawn_all.append(sum(s == want for (s, _), want in zip(got, ORDER, strict=False)))
            shaped_all.append(sum(role == "creativity" for _, role in got))
        n = len(ORDER)
        print(
            f"{name:10s} recognised as drawn: {min(drawn_all)}-{max(drawn_all)} of {n}; "
            f"shape answers per seed: {shaped_all} (mean {sum(shaped_all) / len(shaped_all):.1f}"
            f" of {n}, at least 9 in {sum(x >= 9 for x in shaped_all)} of {len(shaped_all)})"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
