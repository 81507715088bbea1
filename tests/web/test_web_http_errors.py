"""Every HTTP refusal of the panel, the character designer and the classroom hub has one
shape: its status and ``{"error": "what is wrong"}`` (docs/web.md, docs/classroom.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from starlette.testclient import TestClient

from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController


def _error(r: Any, status: int) -> str:
    assert (r.status_code, r.headers["content-type"]) == (status, "application/json"), r.text
    body = r.json()
    assert list(body) == ["error"], body
    assert isinstance(body["error"], str) and body["error"]
    return str(body["error"])


def test_the_panels_refusals_are_one_json_shape(stepped_client: TestClient) -> None:
    assert "no such session" in _error(stepped_client.get("/api/sessions/nope/log"), 404)
    assert _error(stepped_client.get("/api/nothing-here"), 404) == "Not Found"
    assert _error(stepped_client.get("/static/nothing.js"), 404) == "Not Found"
    assert _error(stepped_client.get("/api/stop"), 405) == "Method Not Allowed"
    refused = stepped_client.post("/api/stop", headers={"origin": "http://evil.example"})
    assert _error(refused, 403) == "cross-origin request refused"
    assert "unexpected field" in _error(
        stepped_client.post("/api/design/check", json={"x": 1}), 400
    )
    # the designer's list of problems stands beside the same key
    bad = {"blink": {"kind": "instant", "color": "red", "seconds": -1}}
    r = stepped_client.post("/api/design/try", json={"path": "general.hello", "behaviour": bad})
    assert r.status_code == 422 and r.json()["error"] == "the draft has problems"
    assert [p["path"] for p in r.json()["problems"]] == ["general.hello.blink.seconds"]


def test_an_unknown_host_and_a_missing_token_are_refused_in_the_same_shape(
    stepped: PanelController,
) -> None:
    with TestClient(create_app(stepped), base_url="http://evil.example") as client:
        assert _error(client.get("/api/state"), 403) == "unknown host"
    app = create_app(stepped, token="s3cret", allowed_hosts=None)
    with TestClient(app, base_url="http://192.0.2.1") as client:
        assert "access token missing or wrong" in _error(client.get("/api/state"), 403)


def test_the_hubs_refusals_are_the_panels_shape(tmp_path: Path) -> None:
    pytest.importorskip("paho.mqtt.client", reason="pip install 'yolo-robot[hub]'")
    from yolo_robot.hub.app import create_hub_app
    from yolo_robot.hub.broker import HubLogin
    from yolo_robot.hub.collector import Collector

    c = Collector(tmp_path, HubLogin("mqtt://127.0.0.1:1", "hub", "x"))  # never connected
    with TestClient(create_hub_app(c), base_url="http://127.0.0.1:8766") as client:
        assert "not connected to the broker" in _error(client.post("/api/stop-all"), 503)
        assert "wait must be" in _error(client.post("/api/stop-all?wait=x"), 400)
        assert _error(client.get("/api/nothing-here"), 404) == "Not Found"
        assert _error(client.get("/api/stop-all"), 405) == "Method Not Allowed"
        refused = client.post("/api/stop-all", headers={"origin": "http://evil.example"})
        assert _error(refused, 403) == "cross-origin request refused"
