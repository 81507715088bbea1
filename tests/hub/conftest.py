"""Fixtures for the hub: a real Mosquitto on a free loopback port, its config in tmp_path."""

from __future__ import annotations

import contextlib
import random
import socket
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("paho.mqtt.client", reason="pip install 'yolo-robot[hub]'")

from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.hub.broker import Broker, BrokerSettings, HubLogin, add_robot, hub_login, load_login
from yolo_robot.hub.collector import Collector
from yolo_robot.hub.robot import RobotAgent
from yolo_robot.hub.topics import HubError
from yolo_robot.scenario import find_scenario
from yolo_robot.web.controller import PanelController


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def need_mosquitto() -> None:
    from yolo_robot.hub.broker import find_mosquitto

    try:
        find_mosquitto()
    except HubError:
        pytest.skip("mosquitto is not installed (apt-get install -y mosquitto)")


@dataclass
class HubEnv:
    data: Path
    broker: Broker
    login: HubLogin
    cleanups: list[Callable[[], None]] = field(default_factory=list)

    @property
    def url(self) -> str:
        return self.broker.url

    def add_robot(self, name: str) -> HubLogin:
        return load_login(add_robot(self.data, name, self.url))

    def collector(self, panel_id: str = "hub", **kw: Any) -> Collector:
        c = Collector(self.data, hub_login(self.data, self.url), panel_id=panel_id, **kw)
        c.start()
        self.cleanups.append(c.close)
        assert c.wait_connected(10), "the collector did not connect"
        return c

    def robot(
        self, name: str, *, speed: float = 10.0, seed: int = 1, groups: tuple[str, ...] = ()
    ) -> RobotAgent:
        """A simulated robot (the football scenario, fast time) joined to the hub."""
        login = self.add_robot(name)
        scenario = find_scenario("football")
        controller = PanelController(
            "exuberant",
            make_body=lambda: SimBody(SimWorld(scenario.child_actions(random.Random(seed)))),
            log_dir=self.data / "robots" / name,
            adjustable_time=True,
            seed=seed,
        )
        controller.set_speed(speed)
        agent = RobotAgent(controller, login, groups=groups)
        self.cleanups.append(controller.shutdown)
        self.cleanups.append(agent.close)
        agent.start()
        controller.start()
        return agent


@pytest.fixture
def hub(tmp_path: Path) -> Iterator[HubEnv]:
    need_mosquitto()
    data = tmp_path / "hub"
    broker = Broker(data, BrokerSettings(port=free_port()))
    login = hub_login(data, broker.url)
    broker.start()
    env = HubEnv(data, broker, login)
    try:
        yield env
    finally:
        for cleanup in reversed(env.cleanups):
            with contextlib.suppress(Exception):  # clean up the rest anyway
                cleanup()
        broker.stop()
