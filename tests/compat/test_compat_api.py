"""The original names and signatures (spec §8) and the environment that picks the body."""

from __future__ import annotations

import math
import types
from typing import Any

import pytest

from yolo_robot import compat, launch
from yolo_robot.behaviors import Blink, Composed, Move, StartContext
from yolo_robot.color import Color as EngineColor
from yolo_robot.color import LightState
from yolo_robot.errors import BehaviorError, ConfigError, HardwareError
from yolo_robot.vocab import Direction, Shape, Technique

ORIGINAL_NAMES = [
    "Agent",
    "GeneralProfile",
    "SocialProfile",
    "CreativityProfile",
    "ComposedBehavior",
    "BlinkBehaviorInstant",
    "BlinkBehaviorLinear",
    "BlinkBehaviorEaseIn",
    "BlinkBehaviorEaseOut",
    "BlinkBehaviorEaseInOut",
    "MoveBehaviorStraight",
    "MoveBehaviorSpikes",
    "MoveBehaviorRect",
    "MoveBehaviorCircle",
    "MoveBehaviorLoops",
    "MoveBehaviorCurved",
    "MoveBehaviorForwardAndBack",
    "Color",
    "ColorBrightness",
    "MovementDirection",
    "ShapeType",
    "StoryArcBehaviorType",
]


def test_star_import_gives_the_original_names() -> None:
    namespace: dict[str, Any] = {}
    exec("from yolo_robot.compat import *", namespace)
    missing = [n for n in ORIGINAL_NAMES if n not in namespace]
    assert not missing
    assert set(compat.__all__) >= set(ORIGINAL_NAMES)


def test_enumerations_have_the_original_values() -> None:
    assert [int(e) for e in compat.ShapeType] == list(range(8))
    assert int(compat.ShapeType.LOOPS) == 3 and int(compat.ShapeType.FORWARD_AND_BACK) == 7
    assert (compat.ColorBrightness.LOW, compat.ColorBrightness.MEDIUM) == (120, 180)
    assert int(compat.MovementDirection.ALTERNATING) == 3
    assert int(compat.StoryArcBehaviorType.CONTRAST) == 2
    keys = {e: "b" for e in map(int, compat.ShapeType)}
    assert keys[compat.ShapeType.SPIKES] == "b"  # IntEnum members and ints are one key


def test_color_takes_rgb_and_exposes_channels() -> None:
    c = compat.Color(rgb=(1.0, 0.4, 0.6))
    assert (c.red, c.green, c.blue) == (1.0, 0.4, 0.6)
    assert c.rgb == (1.0, 0.4, 0.6) and c.hex == "#ff6699"
    assert compat.Color("red") == compat.Color(rgb=(1, 0, 0)) == EngineColor(1, 0, 0)
    with pytest.raises(BehaviorError):
        compat.Color(rgb=(2.0, 0.0, 0.0))


def test_color_names_are_the_colour_packages() -> None:
    # The original's colours came from the `colour` package, which reads web colour names.
    assert compat.Color("green").rgb == pytest.approx((0.0, 128 / 255, 0.0))
    assert compat.Color("lime").rgb == (0.0, 1.0, 0.0)
    assert compat.Color("Orange").hex == "#ffa500"
    with pytest.raises(BehaviorError, match="rgb="):
        compat.Color("sea foam")


def test_brightness_may_be_a_level_or_a_number() -> None:
    white = compat.Color(rgb=(1, 1, 1))
    for level, value in ((compat.ColorBrightness.MEDIUM, 180), (200, 200), ("low", 120)):
        b = compat.BlinkBehaviorInstant(compat.Control(), white, level, 1, 1.0, None)
        assert b.brightness == value
    with pytest.raises(BehaviorError):
        compat.BlinkBehaviorInstant(compat.Control(), white, 300, 1, 1.0, None)


def test_behaviours_take_the_control_first() -> None:
    control = compat.Agent("YOLO").getControlRef()
    red = compat.Color(rgb=(1.0, 0.0, 0.0))
    b = compat.BlinkBehaviorEaseIn(control, red, compat.ColorBrightness.HIGH, 3, 2.0, None)
    assert isinstance(b, Blink) and (b.kind, b.repetitions, b.seconds) == ("ease_in", 3, 2.0)
    assert b.color == EngineColor(1, 0, 0) and b.brightness == 255
    m = compat.MoveBehaviorSpikes(control, 95, compat.MovementDirection.ALTERNATING, 2.0, 1.5)
    assert isinstance(m, Move) and m.speed == 90 and m.repetitions == 2  # 2.0 as the presets
    assert m.direction is Direction.ALTERNATING
    both = compat.ComposedBehavior(control, [b, m])
    assert isinstance(both, Composed) and both.parts == (b, m)
    assert compat.ComposedBehavior(control, []).is_empty
    with pytest.raises(BehaviorError):
        compat.MoveBehaviorStraight(control, 50, compat.MovementDirection.NONE, 1, 1.0)
    with pytest.raises(BehaviorError):
        compat.BlinkBehaviorInstant(control, red, 255, 1.5, 1.0, None)


def test_every_kind_maps_to_the_engine() -> None:
    control = compat.Control()
    white = compat.Color(rgb=(1, 1, 1))
    kinds = {
        compat.BlinkBehaviorInstant: "instant",
        compat.BlinkBehaviorLinear: "linear",
        compat.BlinkBehaviorEaseIn: "ease_in",
        compat.BlinkBehaviorEaseOut: "ease_out",
        compat.BlinkBehaviorEaseInOut: "ease_in_out",
    }
    for cls, kind in kinds.items():
        assert cls(control, white, 255, 1, 1.0, None).kind == kind
    shapes = {
        compat.MoveBehaviorStraight: "straight",
        compat.MoveBehaviorSpikes: "spikes",
        compat.MoveBehaviorRect: "rect",
        compat.MoveBehaviorCircle: "circle",
        compat.MoveBehaviorLoops: "loops",
        compat.MoveBehaviorCurved: "curved",
        compat.MoveBehaviorForwardAndBack: "forward_and_back",
        compat.MoveBehaviorEcho: "echo",
    }
    for mcls, shape in shapes.items():
        assert mcls(control, 50, compat.MovementDirection.FORWARD, 1, 1.0).shape == shape


def test_linear_blink_works_and_starts_from_the_lights_at_start() -> None:
    # The original's linear blink crashed, and blinks took their start colour when built.
    b = compat.BlinkBehaviorLinear(compat.Control(), compat.Color("red"), 255, 1, 2.0, None)
    start = LightState(EngineColor(0, 0, 1), 255)
    out = b.sample(1.0, StartContext(light=start))
    assert out.light is not None and out.light.color == EngineColor(0.5, 0, 0.5)


def test_profiles_keep_the_original_signatures() -> None:
    control = compat.Control()
    hello = compat.ComposedBehavior(control, [])
    general = compat.GeneralProfile("G", hello, None, None, None, 0.5)
    assert general.pupeteerBehavior is None and general.minimumTouchTimeInSeconds == 0.5
    assert general.to_profile().minimum_touch_seconds == 0.5
    social = compat.SocialProfile("S", None, 12.0, [hello])
    assert social.to_profile().attention_delay == 12.0
    assert social.to_profile().behaviors == ()  # empty behaviours are dropped, as in files
    loops = compat.MoveBehaviorLoops(control, 30, compat.MovementDirection.FORWARD, 2, 1.5)
    every = {e: loops for e in map(int, compat.ShapeType)}
    mirror, contrast = compat.StoryArcBehaviorType.MIRROR, compat.StoryArcBehaviorType.CONTRAST
    creativity = compat.CreativityProfile(
        "C", 1.0, every, mirror, 2.0, {compat.ShapeType.RECT: loops}, contrast, 3.0, {}, mirror
    ).to_profile()
    assert set(creativity.rising_action.responses) == set(Shape.drawable())
    assert dict(creativity.climax.responses) == {Shape.RECT: loops}
    assert creativity.climax.technique is Technique.CONTRAST
    assert creativity.total_seconds == 360.0
    assert compat.PersonalityProfile is compat.SocialProfile


def test_presets_and_defaults() -> None:
    agent = compat.Agent("YOLO")
    ch = agent.character("EXUBERANT", "HARMONIOUS", "aloof")
    assert ch.general.idle.parts[0].color == EngineColor(0.5, 0.0, 0.5)  # type: ignore[attr-defined]
    assert len(ch.social.behaviors) == 3 and ch.social.attention_delay == 30
    assert ch.creativity.rising_action.minutes == 2.0
    default = agent.character()
    assert default.general.idle.parts[0].color == EngineColor(0.1, 0.1, 0.1)  # type: ignore[attr-defined]
    assert default.social.attention.is_empty and not default.social.behaviors
    assert default.creativity.total_seconds == 15 * 60
    assert agent.character(socialProfile="NEUTRAL").social.behaviors == ()
    with pytest.raises(ValueError, match="EXUBERANT"):
        agent.character(generalProfile="PUNK")
    with pytest.raises(ValueError):
        agent.character(socialProfile="PUNK")
    with pytest.raises(TypeError):
        agent.character(creativityProfile=42)
    assert agent.getBodyRef() is agent.getControlRef()


# -- the environment ---------------------------------------------------------------------
def test_environment_is_checked_all_at_once() -> None:
    with pytest.raises(ConfigError) as err:
        launch.env_settings(
            {"YOLO_ROBOT_BODY": "mars", "YOLO_ROBOT_CLOCK": "fast", "YOLO_ROBOT_SEED": "x"}
        )
    assert len(err.value.problems) == 3


def test_without_hardware_it_says_so_once_and_simulates(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(launch, "_pi_module", lambda: None)
    said: list[str] = []
    sel = launch.env_settings({}, said.append)
    assert (sel.body, sel.clock, sel.scenario) == ("sim", "virtual", "football")
    assert len(said) == 1 and "simulator" in said[0]


def test_detected_hardware_selects_the_pi(monkeypatch: pytest.MonkeyPatch) -> None:
    fake = types.SimpleNamespace(detect=lambda: types.SimpleNamespace(ok=True))
    monkeypatch.setattr(launch, "_pi_module", lambda: fake)
    sel = launch.env_settings(
        {"YOLO_ROBOT_SCENARIO": "taps", "YOLO_ROBOT_SEED": "5"}, lambda s: None
    )
    assert (sel.body, sel.clock, sel.scenario, sel.seed) == ("pi", "real", None, 5)
    with pytest.raises(ConfigError):
        launch.env_settings({"YOLO_ROBOT_CLOCK": "virtual"}, lambda s: None)


def test_asking_for_the_pi_without_its_drivers_is_an_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(launch, "_pi_module", lambda: None)
    with pytest.raises(HardwareError, match="yolo-robot\\[pi\\]"):
        launch._build_pi_body()


def test_the_pi_body_is_built_by_the_drivers(monkeypatch: pytest.MonkeyPatch) -> None:
    from yolo_robot.body.fake import FakeBody

    built: list[object] = []

    def build_pi_body(config: object) -> FakeBody:
        built.append(config)
        return FakeBody()

    monkeypatch.setattr(
        launch, "_pi_module", lambda: types.SimpleNamespace(build_pi_body=build_pi_body)
    )
    assert isinstance(launch._build_pi_body(), FakeBody) and len(built) == 1


def test_scripted_shapes_answer_with_the_latest_drag() -> None:
    now = [0.0]
    shapes = launch.ScriptedShapes([(5.0, Shape.LOOPS), (1.0, Shape.SPIKES)], lambda: now[0])
    assert not shapes.classify([]).recognised
    now[0] = 2.0
    assert shapes.classify([]).shape is Shape.SPIKES
    now[0] = math.inf
    assert shapes.classify([]).shape is Shape.LOOPS
