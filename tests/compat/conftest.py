"""Run an original-style example script in-process, as its user would, in the simulator.

Runs are cached for the test session: several tests look at the same story, and a story is
deterministic given its script, seed and scenario.
"""

from __future__ import annotations

import runpy
from collections.abc import Callable

import pytest

from tests.compat.compat_support import EXAMPLES, Ran
from yolo_robot.log import read_log


@pytest.fixture(scope="session")
def run_example(tmp_path_factory: pytest.TempPathFactory) -> Callable[..., Ran]:
    cache: dict[tuple[str, int, str], Ran] = {}
    folder = tmp_path_factory.mktemp("example-logs")

    def run(script: str, seed: int = 1, scenario: str = "football") -> Ran:
        key = (script, seed, scenario)
        if key in cache:
            return cache[key]
        log = folder / f"{script}-{seed}-{len(cache)}.jsonl"
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv("YOLO_ROBOT_BODY", "sim")
            mp.setenv("YOLO_ROBOT_CLOCK", "virtual")
            mp.setenv("YOLO_ROBOT_SCENARIO", scenario)
            mp.setenv("YOLO_ROBOT_SEED", str(seed))
            mp.setenv("YOLO_ROBOT_LOG", str(log))
            mp.setenv("YOLO_ROBOT_QUIET", "1")
            namespace = runpy.run_path(str(EXAMPLES / f"{script}.py"), run_name="__main__")
        cache[key] = Ran(namespace["agent"], list(read_log(log)))
        return cache[key]

    return run
