"""What ``fsync`` per event costs the session log, on this machine's disk.

    python benchmarks/log_fsync.py [--folder DIR] [--events 2000]

Writes the same small event with and without ``SessionLog(fsync=True)`` (twice each,
alternating) and prints the mean, median, 99th percentile and worst time per event. Run it
in the folder the logs go to (an SD card on a robot is much slower than an SSD).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from yolo_robot.events import Event, EventType
from yolo_robot.log import SessionLog


def per_event(folder: Path, n: int, fsync: bool) -> list[float]:
    """Seconds each of ``n`` writes took."""
    with tempfile.TemporaryDirectory(dir=folder) as d:
        log = SessionLog(Path(d) / "bench.jsonl", fsync=fsync)
        log.keep = False
        log.open()
        event = Event(1.0, EventType.TOUCH_END, {"duration": 0.5})
        times = []
        for _ in range(n):
            t0 = time.perf_counter()
            log.write(event)
            times.append(time.perf_counter() - t0)
        log.close()
    return sorted(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--folder", default=".", help="where to write (default: here)")
    ap.add_argument("--events", type=int, default=2000)
    a = ap.parse_args()
    for fsync in (False, True, False, True):
        t = per_event(Path(a.folder), a.events, fsync)
        n = len(t)
        print(
            f"fsync={'on ' if fsync else 'off'}: mean {1e6 * sum(t) / n:7.1f} µs, "
            f"p50 {1e6 * t[n // 2]:7.1f} µs, p99 {1e6 * t[int(0.99 * n)]:7.1f} µs, "
            f"max {1e6 * t[-1]:7.1f} µs"
        )


if __name__ == "__main__":
    main()
