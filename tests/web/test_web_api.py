"""The panel's HTTP API and WebSocket protocol, in-process (Starlette's TestClient)."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import pytest
from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from tests.web.conftest import SteppedClient
from tests.web.stepping import clocks_on
from tests.web.web_support import BASE, WS_URL, LiveServer
from yolo_robot.clock import ManualTime
from yolo_robot.shapes.base import Point, Recognition
from yolo_robot.vocab import Shape
from yolo_robot.web.app import create_app
from yolo_robot.web.controller import MAX_UPLOAD_BYTES, PanelController, behavior_catalogue
from yolo_robot.web.protocol import MAX_MESSAGE_BYTES

GOOD_TOML = """
name = "Tester"
[general]
puppeteer = { blink = { kind = "instant", color = "green", brightness = "high", repetitions = 0, seconds = 1.0 } }
"""  # noqa: E501


# How long a stepped wait may take on the machine's clock before it is called stuck.
STUCK_SECONDS = 30.0


class WS:
    """A WebSocket test session with helpers that skip frames until a condition holds."""

    def __init__(self, raw: Any, wall: ManualTime | None = None) -> None:
        self.raw = raw
        #: A stepped panel's wall time: ``until`` lets it pass unless told otherwise.
        self.wall = wall
        self.state: dict[str, Any] = {}
        self.events: list[dict[str, Any]] = []

    def send(self, **msg: Any) -> None:
        self.raw.send_text(json.dumps(msg))

    def next(self) -> dict[str, Any]:
        msg: dict[str, Any] = json.loads(self.raw.receive_text())
        if msg["type"] == "state":
            self.state = msg
            self.events.extend(msg["events"])
        return msg

    def reply(self, request: str | None = None, limit: int = 400) -> dict[str, Any]:
        for _ in range(limit):
            msg = self.next()
            if msg["type"] in ("ok", "error") and (request is None or msg["request"] == request):
                return msg
        raise AssertionError(f"no reply to {request}")

    def until(
        self,
        cond: Callable[[dict[str, Any]], bool],
        seconds: float = 5.0,
        *,
        wall: ManualTime | None = None,
        step: float = 0.02,
    ) -> dict[str, Any]:
        """The first state frame that meets ``cond``. With ``wall`` (a stepped panel), each
        frame lets ``step`` seconds of wall time pass, and ``seconds`` is that time, not
        the machine's: the session moves only as the test says. Without ``wall``, the
        client's own (`SteppedClient`), if any."""
        wall = wall if wall is not None else self.wall
        deadline = time.monotonic() + seconds
        # A stepped panel whose time stands still (step 0) waits for ticks already due: if
        # they never meet ``cond``, only the machine's clock can end the wait.
        stuck = time.monotonic() + max(seconds, STUCK_SECONDS)
        waited = 0.0
        while (waited <= seconds) if wall is not None else (time.monotonic() < deadline):
            if time.monotonic() > stuck:
                raise AssertionError(f"stepped time stood still; last state {self.state}")
            msg = self.next()
            if msg["type"] == "state" and cond(msg):
                return msg
            if wall is not None:
                wall.advance(step)
                waited += step
        raise AssertionError(f"condition not met in {seconds} s; last state {self.state}")


@contextmanager
def connect(client: TestClient, url: str = WS_URL) -> Iterator[WS]:
    with client.websocket_connect(url) as raw:
        yield WS(raw, getattr(client, "wall", None))


def test_page_and_static_assets_are_served(client: TestClient) -> None:
    r = client.get("/")
    assert r.status_code == 200
    assert '<canvas id="mat"' in r.text
    assert "Content-Security-Policy" in r.headers
    assert client.get("/static/app.js").status_code == 200
    assert client.get("/static/style.css").status_code == 200
    assert client.get("/static/../controller.py").status_code == 404


def test_config_lists_characters_and_behaviours(client: TestClient) -> None:
    cfg = client.get("/api/config").json()
    assert "mickey" in cfg["characters"]
    assert cfg["character"] == "Exuberant"
    ids = [b["id"] for b in cfg["behaviours"]]
    assert {"hello", "puppeteer", "social.0", "climax.spikes"} <= set(ids)
    assert cfg["simulated"] and cfg["adjustable_time"]


def test_hold_plays_the_puppeteer_in_white(client: TestClient) -> None:
    with connect(client) as ws:
        ws.send(type="hold")
        assert ws.reply("hold")["type"] == "ok"
        s = ws.until(lambda s: s["held"])
        assert s["behavior"]["role"] == "puppeteer"
        assert s["light"]["emitted"] == "#ffffff"
        assert s["wheels"] == [0.0, 0.0, 0.0]


def test_moves_while_held_reach_the_engine_as_counts(
    client: TestClient, controller: PanelController
) -> None:
    with connect(client) as ws:
        ws.send(type="hold")
        ws.until(lambda s: s["held"])
        for _ in range(10):
            ws.send(type="move", dx=40.0, dy=-20.0)
        s = ws.until(lambda s: s["robot"]["x"] > 0.09)
        assert s["robot"]["x"] == pytest.approx(400 / 4000, abs=1e-3)
        assert s["robot"]["y"] == pytest.approx(-200 / 4000, abs=1e-3)
        ws.send(type="release")
        s = ws.until(lambda s: not s["held"])
        assert any(e["type"] == "touch_end" for e in ws.events)
        assert len(s["trail"]) > 0 or s["trail_len"] > 1


def test_the_trail_says_which_points_the_hand_made_and_when() -> None:
    """Two colours on the mat: the child's drags (held) and the robot's own driving."""
    from yolo_robot.body.sim import SimWorld
    from yolo_robot.kinematics import WheelCommand

    world = SimWorld()
    world.hold()
    world.nudge(400.0, 0.0)  # the hand: 10 cm to the right
    world.release()
    world.command = WheelCommand((0.5, 0.5, 0.0), (True, False, False))
    world.advance(1.0)  # the wheels drive it on
    assert world.trail_by_hand == [False, True, False]
    assert world.trail[1] == (0.0, pytest.approx(0.1), 0.0)
    assert world.trail[2][1:] != world.trail[1][1:]  # driven away from where the hand left it


def test_trail_points_carry_time_and_hand(client: TestClient, controller: PanelController) -> None:
    with connect(client) as ws:
        ws.send(type="hold")
        ws.until(lambda s: s["held"])
        ws.send(type="move", dx=400.0, dy=0.0)
        ws.until(lambda s: s["robot"]["x"] > 0.09)
        ws.send(type="release")
        ws.until(lambda s: not s["held"])
    trail = controller.trail_since(controller.snapshot()["generation"], 0)
    assert trail[0] == [0.0, 0.0, 0.0, 0]
    dragged = [p for p in trail if p[0] == pytest.approx(0.1) and p[1] == 0.0]
    assert dragged and dragged[0][3] == 1 and dragged[0][2] >= 0.0


def test_a_page_that_goes_away_while_holding_lets_go(
    client: TestClient, controller: PanelController
) -> None:
    with connect(client) as ws:
        ws.send(type="hold")
        ws.until(lambda s: s["held"])
    with connect(client) as ws:
        ws.until(lambda s: not s["held"])
        assert any(e["type"] == "touch_end" for e in ws.events)


def test_a_long_touch_gets_hello_then_a_response(
    stepped_client: TestClient, wall: ManualTime
) -> None:
    with connect(stepped_client) as ws:
        ws.send(type="speed", value=10)
        ws.send(type="hold")
        held = ws.until(lambda s: s["held"], wall=wall)
        # 1.6 s of session time: longer than the minimum touch. The wait asks for 1.5 s of
        # it, so that rounding in the ticks due by then can never leave it waiting forever.
        wall.advance(0.16)
        s = ws.until(lambda s: s["t"] >= held["t"] + 1.5, wall=wall, step=0.0)
        ws.send(type="release")

        def started(role: str) -> list[dict[str, Any]]:
            # from the event stream, which the page gets whole (frames may skip a short one)
            return [e for e in ws.events if e["type"] == "behavior_start" and e["role"] == role]

        ws.until(lambda s: bool(started("hello")), wall=wall)
        s = ws.until(lambda s: bool(started("social")), 60.0, wall=wall)
        assert s["phase"] == "rising_action"
        assert s["time_left"] < 9 * 60
        touch = [e for e in ws.events if e["type"] in ("touch_start", "touch_end")]
        assert touch[-1]["type"] == "touch_end" and touch[-1]["duration"] >= 1.5
        assert started("hello")[0]["trigger"] == "first_touch"


BAD_MESSAGES: list[tuple[str, str]] = [
    ("not json at all", "not a JSON message"),
    ("[1, 2]", "JSON object"),
    ('{"type": "explode"}', "unknown message type"),
    ('{"no": "type"}', "unknown message type"),
    ('{"type": "move", "dx": 1}', "missing field 'dy'"),
    ('{"type": "move", "dx": "1", "dy": 0}', "finite number"),
    ('{"type": "move", "dx": 1e308, "dy": 0}', "at most"),
    ('{"type": "move", "dx": NaN, "dy": 0}', "finite number"),
    ('{"type": "move", "dx": true, "dy": 0}', "finite number"),
    ('{"type": "hold", "extra": 1}', "unexpected field"),
    ('{"type": "speed", "value": 3}', "speed must be one of"),
    ('{"type": "speed", "value": -10}', "speed must be one of"),
    ('{"type": "pause", "paused": "yes"}', "true or false"),
    ('{"type": "character", "name": "../../../etc/passwd"}', "no character named"),
    ('{"type": "character", "name": "/etc/passwd.toml"}', "no character named"),
    ('{"type": "character", "name": ""}', "must not be empty"),
    ('{"type": "play", "behavior": "rm -rf /"}', "no behaviour"),
    ('{"type": "play", "behavior": 5}', "must be a string"),
    ('{"type": "ping", "id": {"a": 1}}', "id must be"),
    ('{"type": "move", "dx": 1, "dy": 1}', "hold the robot"),
]


@pytest.mark.parametrize(("raw", "expected"), BAD_MESSAGES)
def test_bad_messages_get_an_error_and_leave_the_session_unharmed(
    client: TestClient, controller: PanelController, raw: str, expected: str
) -> None:
    with connect(client) as ws:
        ws.raw.send_text(raw)
        reply = ws.reply()
        assert reply["type"] == "error"
        assert expected in reply["message"]
        ticks = ws.until(lambda s: True)["t"]
        assert ws.until(lambda s: s["t"] > ticks)["status"] == "running"
        assert controller.running
        assert controller.character.name == "Exuberant"


def test_oversized_message_is_refused(client: TestClient) -> None:
    with connect(client) as ws:
        ws.raw.send_text(json.dumps({"type": "ping", "pad": "x" * MAX_MESSAGE_BYTES}))
        assert "larger than" in ws.reply()["message"]
        ws.send(type="ping")
        assert ws.reply("ping")["type"] == "ok"


def test_oversized_upload_is_refused_and_nothing_applied(
    client: TestClient, controller: PanelController
) -> None:
    with connect(client) as ws:
        ws.send(type="upload", filename="big.toml", text="#" * (MAX_UPLOAD_BYTES + 1))
        reply = ws.reply("upload")
        assert reply["type"] == "error" and "KiB" in reply["message"]
    assert controller.character.name == "Exuberant"


def test_bad_upload_reports_every_problem_and_applies_nothing(
    client: TestClient, controller: PanelController
) -> None:
    generation = controller.snapshot()["generation"]
    bad = 'name = "Broken"\n[general]\nhello = { move = { shape = "loop" } }\n'
    with connect(client) as ws:
        ws.send(type="upload", filename="../../broken.toml", text=bad)
        reply = ws.reply("upload")
    assert reply["type"] == "error"
    assert "broken.toml:" in reply["message"]
    assert "'loop' is not one of" in reply["message"]
    assert "/" not in reply["message"].split(":")[0]
    assert controller.character.name == "Exuberant"
    assert controller.snapshot()["generation"] == generation


def test_a_binary_upload_says_it_is_not_text_as_check_does(
    client: TestClient, controller: PanelController
) -> None:
    """The page's ``File.text()`` turns bytes that are not UTF-8 into U+FFFD."""
    with connect(client) as ws:
        ws.send(type="upload", filename="photo.toml", text='name = "x"\n\ufffdPNG\x1a')
        reply = ws.reply("upload")
    assert reply["type"] == "error"
    assert reply["message"] == (
        "photo.toml: not UTF-8 text (a byte that is not text on line 2); save it as UTF-8"
    )
    assert controller.character.name == "Exuberant"


def test_good_upload_becomes_the_character(client: TestClient, controller: PanelController) -> None:
    with connect(client) as ws:
        ws.send(type="upload", filename="tester.toml", text=GOOD_TOML)
        reply = ws.reply("upload")
        assert reply == {"type": "ok", "request": "upload", "id": None, "character": "Tester"}
        ws.until(lambda s: s["character"] == "Tester")
        ws.send(type="hold")
        s = ws.until(lambda s: s["held"])
        assert s["light"]["emitted"] == "#00ff00"


def test_choosing_a_character_starts_a_new_session(
    client: TestClient, controller: PanelController
) -> None:
    with connect(client) as ws:
        first = ws.until(lambda s: True)["generation"]
        ws.send(type="character", name="mickey")
        # the new session's first frame can come before or after the reply: keep both
        reply: dict[str, Any] | None = None
        s: dict[str, Any] | None = None
        for _ in range(400):
            msg = ws.next()
            if msg["type"] in ("ok", "error") and msg.get("request") == "character":
                reply = msg
            elif msg["type"] == "state" and msg["generation"] > first and s is None:
                s = msg
            if reply is not None and s is not None:
                break
        assert reply is not None and reply["type"] == "ok"
        assert s is not None and s["character"] == "Mickey" and s["reset"]
        # the new session's events reach the page too (the log's seq restarts at 0)
        ws.events.clear()
        ws.send(type="hold")
        ws.until(lambda s: any(e["type"] == "touch_start" for e in ws.events))
        cfg = client.get("/api/config").json()
        assert cfg["character"] == "Mickey"


def test_wizard_of_oz_play_starts_the_behaviour_now(client: TestClient) -> None:
    with connect(client) as ws:
        ws.send(type="play", behavior="social.0")
        assert ws.reply("play")["type"] == "ok"
        s = ws.until(lambda s: s["behavior"] is not None and s["behavior"]["role"] == "manual")
        assert s["behavior"]["info"] == {"trigger": "manual"}
        ws.until(lambda s: any(w != 0 for w in s["wheels"]))


def test_pause_freezes_session_time_and_speed_changes_it(
    stepped_client: TestClient, stepped: PanelController, wall: ManualTime
) -> None:
    with connect(stepped_client) as ws:
        ws.until(lambda s: s["t"] >= 0.5, wall=wall)
        ws.send(type="pause", paused=True)
        assert ws.reply("pause")["type"] == "ok"
        frozen = ws.until(lambda s: s["paused"])["t"]
        wall.advance(30.0)  # half a minute paused: the story does not move
        assert ws.until(lambda s: True)["t"] == frozen
        ws.send(type="speed", value=10)
        ws.send(type="pause", paused=False)
        s = ws.until(lambda s: not s["paused"] and s["speed"] == 10)
        t0 = s["t"]
        wall.advance(0.2)  # 2 s of session time at 10x
        s = ws.until(lambda s: s["t"] >= t0 + 2.0 - 0.02 - 1e-9, wall=wall, step=0.0)
        assert s["t"] - t0 == pytest.approx(2.0, abs=0.02 + 1e-9)  # to the tick


def test_stop_ends_the_session_and_stops_the_wheels(
    client: TestClient, controller: PanelController
) -> None:
    with connect(client) as ws:
        ws.send(type="play", behavior="social.0")
        ws.until(lambda s: any(w != 0 for w in s["wheels"]))
        ws.send(type="stop")
        s = ws.until(lambda s: s["status"] == "ended")
        assert s["end_reason"] == "panel_stop"
        assert controller.wait_ended()
        world = controller.live.world if controller.live else None
        assert world is not None and world.command.is_stopped and world.light.is_off
        ws.send(type="hold")
        assert "press Start" in ws.reply("hold")["message"]
        ws.send(type="start")
        assert ws.until(lambda s: s["status"] == "running")["reset"]


def test_pause_or_speed_after_a_stop_still_shows_the_wheels_stopped(
    client: TestClient, controller: PanelController
) -> None:
    """A change of time after the end publishes again: it showed the last wheel command,
    as if the STOP had left the wheels running."""
    with connect(client) as ws:
        ws.send(type="play", behavior="climax.loops")
        ws.until(lambda s: any(w != 0 for w in s["wheels"]))
        ws.send(type="stop")
        ws.until(lambda s: s["status"] == "ended")
        assert controller.wait_ended()
        for msg in ({"type": "pause", "paused": True}, {"type": "speed", "value": 2}):
            ws.send(**msg)
            assert ws.reply(msg["type"])["type"] == "ok"
            s = ws.until(lambda s: s["seq"] > controller.snapshot_seq - 1)
            assert s["status"] == "ended" and s["wheels"] == [0.0, 0.0, 0.0], msg
            assert not s["held"]
    assert controller.snapshot()["wheels"] == [0.0, 0.0, 0.0]


def test_stop_while_the_robot_is_held_lets_it_go(
    client: TestClient, controller: PanelController
) -> None:
    """A STOP pressed while a child holds the robot: the stopped page says it is not held
    (it kept "HELD" until a new session began)."""
    with connect(client) as ws:
        ws.send(type="hold")
        assert ws.until(lambda s: s["held"])["status"] == "running"
        ws.send(type="stop")
        s = ws.until(lambda s: s["status"] == "ended")
        assert s["held"] is False
        assert controller.wait_ended()
        assert controller.snapshot()["held"] is False


def test_stop_over_http_while_paused(client: TestClient, controller: PanelController) -> None:
    controller.set_paused(True)
    assert client.post("/api/stop").json()["type"] == "ok"
    assert controller.wait_ended(2.0)
    assert client.get("/api/state").json()["end_reason"] == "panel_stop"


def test_log_download_is_jsonl_of_the_session(client: TestClient) -> None:
    with connect(client) as ws:
        ws.send(type="hold")
        ws.until(lambda s: s["held"])
    r = client.get("/api/log")
    assert r.headers["content-type"].startswith("application/x-ndjson")
    assert "attachment" in r.headers["content-disposition"]
    records = [json.loads(line) for line in r.text.splitlines()]
    assert records[0]["type"] == "session_start"
    assert records[0]["app"] == "web-panel"
    assert any(rec["type"] == "touch_start" for rec in records)


class SpikesRecognizer:
    """Stands in for the colleague's recogniser: every path is spikes."""

    def __init__(self) -> None:
        self.calls = 0

    def classify(self, points: Sequence[Point]) -> Recognition:
        self.calls += 1
        return Recognition(Shape.SPIKES, 0.875)


def test_recognised_shape_and_creativity_response_reach_the_page() -> None:
    recognizer = SpikesRecognizer()
    wall = ManualTime()
    controller = PanelController("exuberant", recognizer=recognizer, seed=3, wall=wall)
    controller.start()
    try:
        with TestClient(create_app(controller), base_url=BASE) as client, connect(client) as ws:
            ws.send(type="speed", value=10)
            ws.send(type="hold")
            ws.until(lambda s: s["held"], wall=wall)
            for i in range(30):
                ws.send(type="move", dx=30.0, dy=60.0 if i % 6 < 3 else -60.0)
                assert ws.reply("move")["type"] == "ok"
                wall.advance(0.01)  # 0.1 s of session time between hand movements
            ws.send(type="release")
            s = ws.until(lambda s: s["shape"] is not None, wall=wall)
            assert s["shape"]["shape"] == "spikes"
            assert s["shape"]["confidence"] == 0.875
            # the answer is the whole gesture's, final (not a provisional held shape)
            s = ws.until(
                lambda s: s["shape"] is not None and s["shape"]["window"] == "gesture", wall=wall
            )
            assert s["shape"]["provisional"] is False
            assert recognizer.calls >= 1
            ws.until(
                lambda s: (
                    s["behavior"] is not None and s["behavior"]["role"] in ("social", "creativity")
                ),
                8.0,
                wall=wall,
            )
            assert any(e["type"] == "shape" for e in ws.events)
    finally:
        controller.shutdown()


def test_catalogue_skips_empty_behaviours() -> None:
    from yolo_robot.characters import find_character

    cat = behavior_catalogue(find_character("hello-world"))
    assert list(cat) == ["hello"]


# -- security -------------------------------------------------------------------------------


def test_unknown_host_is_refused(controller: PanelController) -> None:
    with TestClient(create_app(controller), base_url="http://evil.example") as client:
        assert client.get("/").status_code == 403
        with pytest.raises(WebSocketDisconnect), client.websocket_connect("ws://evil.example/ws"):
            pass


def test_cross_origin_websocket_and_post_are_refused(client: TestClient) -> None:
    with (
        pytest.raises(WebSocketDisconnect),
        client.websocket_connect(WS_URL, headers={"origin": "http://evil.example"}),
    ):
        pass
    r = client.post("/api/stop", headers={"origin": "http://evil.example"})
    assert r.status_code == 403
    with client.websocket_connect(WS_URL, headers={"origin": BASE}) as raw:
        raw.send_text('{"type": "ping"}')


def test_token_is_required_on_http_and_websocket(controller: PanelController) -> None:
    app = create_app(controller, token="s3cret", allowed_hosts=None)
    with TestClient(app, base_url="http://192.0.2.1") as client:
        assert client.get("/").status_code == 403
        assert client.get("/api/state").status_code == 403
        assert client.get("/?token=wrong").status_code == 403
        with pytest.raises(WebSocketDisconnect), client.websocket_connect("ws://192.0.2.1/ws"):
            pass
        r = client.get("/?token=s3cret")
        assert r.status_code == 200
        assert "yolo_token" in r.headers["set-cookie"]
        assert "HttpOnly" in r.headers["set-cookie"]
        # the page's later requests carry the cookie
        assert client.get("/static/app.js").status_code == 200
        with client.websocket_connect("ws://192.0.2.1/ws?token=s3cret") as raw:
            raw.send_text('{"type": "ping"}')


def test_a_client_that_never_reads_does_not_stall_the_loop() -> None:
    """A real server and a socket that never reads: the loop runs every tick that is due.

    The panel's wall time is stepped: 1.5 s pass, so exactly the ticks due by then must
    run while the client's socket is full (the loop never waits for the page).
    """
    from websockets.sync.client import connect as ws_connect

    wall = ManualTime()
    controller = PanelController("exuberant", seed=5, wall=wall)
    server = LiveServer(controller)
    controller.start()
    try:
        url = server.url.replace("http", "ws") + "ws"
        # max_queue=1: after one unread message the client stops reading the socket, so
        # the server's writes back up in TCP as with a frozen browser tab.
        with ws_connect(url, max_size=None, max_queue=1, close_timeout=1) as stuck:
            stuck.send('{"type": "hold"}')
            live = controller.live
            assert live is not None
            for _ in range(100):  # the hold reaches the loop at its next tick
                wall.advance(0.02)
                if _wait_for(lambda: controller.snapshot()["held"], 0.2):
                    break
            t0 = live.session.now
            wall.advance(1.5)
            due = t0 + 1.5
            assert _wait_for(lambda: live.session.now >= due - 1e-9, 30.0)
            assert live.session.now == pytest.approx(due, abs=1e-9)  # every tick ran
            assert controller.snapshot()["held"]
    finally:
        server.close()


def _wait_for(cond: Callable[[], bool], seconds: float) -> bool:
    """Wait (bounded) for the session thread to get somewhere; it is not a timing check."""
    deadline = time.monotonic() + seconds
    while not cond():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


def test_the_same_app_drives_any_body_and_stop_stops_its_wheels() -> None:
    """What ``run --panel`` needs: a real body, watched and triggered, always stoppable."""
    from yolo_robot.body.fake import FakeBody

    body = FakeBody()
    wall = ManualTime()  # a real robot's clock, made by the factory the test injects
    controller = PanelController(
        "exuberant",
        make_body=lambda: body,
        seed=2,
        clock_factory=clocks_on(wall),
    )
    controller.start()
    try:
        with SteppedClient(create_app(controller), wall) as client, connect(client) as ws:
            cfg = client.get("/api/config").json()
            assert not cfg["simulated"] and not cfg["adjustable_time"]
            ws.send(type="hold")
            assert "real robot" in ws.reply("hold")["message"]
            ws.send(type="speed", value=2)
            assert "only for the simulator" in ws.reply("speed")["message"]
            body.touch.touched = True  # the child touches the real robot
            s = ws.until(lambda s: s["held"])
            assert s["sensors"]["touched"] and s["robot"] is None
            assert s["light"]["emitted"] == "#ffffff"
            body.touch.touched = False
            ws.until(lambda s: s["behavior"] is not None and s["behavior"]["role"] == "hello")
            ws.send(type="play", behavior="social.0")
            assert ws.reply("play")["type"] == "ok"
            ws.until(lambda s: any(w != 0 for w in s["wheels"]))
            assert not body.wheels.command.is_stopped
            ws.send(type="stop")
            s = ws.until(lambda s: s["status"] == "ended")
            assert controller.wait_ended()
            assert body.wheels.command.is_stopped and body.lights.state.is_off
            assert s["wheels"] == [0.0, 0.0, 0.0]
    finally:
        controller.shutdown()


# -- bad input that used to crash (issue 13) -------------------------------------------------
HOSTILE_MESSAGES = [
    ("[" * 2000 + "]" * 2000, "nested more than"),
    ('{"type": "move", "dx": ' + "9" * 5000 + ', "dy": 0}', "more than 4300 digits"),
    ('{"type": "upload", "filename": "a.toml", "text": "\\ud800"}', "not valid Unicode"),
    ('{"type": "character", "name": "\\u001b[2J"}', "no character named"),
]


@pytest.mark.parametrize(("raw", "expected"), HOSTILE_MESSAGES)
def test_hostile_messages_get_one_error_and_the_connection_stays(
    client: TestClient, raw: str, expected: str
) -> None:
    with connect(client) as ws:
        ws.raw.send_text(raw)
        reply = ws.reply()
        assert reply["type"] == "error"
        assert expected in reply["message"]
        assert "\x1b" not in reply["message"]
        ws.send(type="ping")
        assert ws.reply("ping")["type"] == "ok"


def test_a_handler_that_crashes_gets_one_error_reply_and_one_log_line(
    client: TestClient, controller: PanelController, monkeypatch: pytest.MonkeyPatch, caplog: Any
) -> None:
    def broken(behaviour_id: str) -> None:
        raise KeyError("boom")

    monkeypatch.setattr(controller, "play", broken)
    with connect(client) as ws, caplog.at_level("ERROR", logger="yolo_robot.web"):
        ws.send(type="play", behavior="hello", id=3)
        reply = ws.reply("play")
        assert reply == {
            "type": "error",
            "request": "play",
            "id": 3,
            "message": "play: could not be done (KeyError); see the server log",
        }
        ws.send(type="ping")
        assert ws.reply("ping")["type"] == "ok"
    records = [r for r in caplog.records if r.name == "yolo_robot.web"]
    assert len(records) == 1
    assert records[0].exc_info is None  # one line, no traceback
    assert "'play' message failed (KeyError" in records[0].getMessage()


def test_hold_move_and_release_are_done_without_a_worker_thread(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The hand's commands only queue a call for the session: the event loop does them."""
    import asyncio

    import yolo_robot.web.app as app_module

    threaded: list[str] = []
    real_to_thread = asyncio.to_thread

    async def to_thread(fn: Any, *args: Any) -> Any:
        threaded.append(getattr(args[-1], "type", "?") if args else "?")
        return await real_to_thread(fn, *args)

    monkeypatch.setattr(app_module.asyncio, "to_thread", to_thread)
    with connect(client) as ws:
        ws.send(type="hold")
        assert ws.reply("hold")["type"] == "ok"
        ws.send(type="move", dx=40.0, dy=0.0)
        assert ws.reply("move")["type"] == "ok"
        ws.send(type="release")
        assert ws.reply("release")["type"] == "ok"
        ws.send(type="speed", value=2.0)
        assert ws.reply("speed")["type"] == "ok"
    assert threaded == ["speed"]
