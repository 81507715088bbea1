"""Every planner rule of spec §5, each as a scenario run on the simulated body."""

from __future__ import annotations

import random
import tomllib

import pytest

from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.characters import Character, list_characters
from yolo_robot.clock import VirtualClock
from yolo_robot.color import BLACK, WHITE, Color, LightState
from yolo_robot.kinematics import WheelCommand
from yolo_robot.log import SessionLog
from yolo_robot.scenario import parse_scenario
from yolo_robot.session import Session
from yolo_robot.shapes.base import FixedRecognizer
from yolo_robot.vocab import Shape

from ..conftest import Played, character, play, touches

TESTER = """
name = "Tester"
[general]
minimum_touch_seconds = 1.0
[general.hello]
blink = { kind = "instant", color = "green", repetitions = 1, seconds = 2.0 }
[general.goodbye]
blink = { kind = "instant", color = "blue", repetitions = 1, seconds = 1.0 }
[general.puppeteer]
blink = { kind = "instant", color = "white", brightness = "high", repetitions = 0, seconds = 1.0 }
[general.idle]
blink = { kind = "ease_in_out", color = [0.1, 0.1, 0.1], repetitions = 1, seconds = 2.0 }
[social]
attention_delay = 10.0
[social.attention]
blink = { kind = "instant", color = "red", repetitions = 1, seconds = 1.0 }
%(social)s
[creativity.rising_action]
minutes = 1.0
technique = "mirror"
[creativity.rising_action.responses.spikes]
move = { shape = "spikes", speed = 50, repetitions = 1, seconds = 2.0 }
[creativity.rising_action.responses.straight]
move = { shape = "straight", speed = 50, repetitions = 1, seconds = 2.0 }
[creativity.climax]
minutes = 1.0
technique = "contrast"
[creativity.climax.responses.spikes]
move = { shape = "spikes", speed = 90, repetitions = 1, seconds = 2.0 }
[creativity.climax.responses.straight]
move = { shape = "straight", speed = 90, repetitions = 1, seconds = 2.0 }
[creativity.climax.responses.loops]
move = { shape = "loops", speed = 90, repetitions = 1, seconds = 2.0 }
[creativity.falling_action]
minutes = 1.0
technique = "mirror"
"""
SOCIAL = """[[social.behaviours]]
blink = { kind = "instant", color = "yellow", repetitions = 1, seconds = 1.0 }
move = { shape = "straight", speed = 50, repetitions = 1, seconds = 2.0 }"""


def make_tester(social: bool = True, recognition: str = "gesture") -> Character:
    text = TESTER % {"social": SOCIAL if social else ""}
    return character(text.replace("[general]\n", f'[general]\nrecognition = "{recognition}"\n'))


def record_ticks(p_session: Session, store: list[tuple[float, WheelCommand, LightState]]) -> None:
    p_session.tick_listeners.append(lambda s, d: store.append((s.now, s.wheels, d.light)))


def test_nothing_happens_before_the_first_touch() -> None:
    p = play(make_tester(), touches((20.0, 22.0)))
    first = p.events[1]
    assert first == {"t": 20.0, "type": "touch_start"}
    assert all(e["t"] >= 20.0 for e in p.events[1:])
    assert p.world.lights_log[0][0] == 20.0  # the lights stayed dark until the touch


def test_touch_starts_the_puppeteer_and_release_starts_hello_and_the_story() -> None:
    p = play(make_tester(), touches((1.0, 3.0)))
    pup = p.starts("puppeteer")[0]
    assert pup["t"] == 1.0 and pup["trigger"] == "touch_start"
    assert p.of("touch_end")[0] == {"t": 3.0, "type": "touch_end", "duration": 2.0}
    assert p.of("behavior_end", role="puppeteer")[0]["t"] == 3.0
    assert p.of("phase")[0] == {"t": 3.0, "type": "phase", "phase": "rising_action"}
    assert p.starts("hello")[0]["t"] == 3.0
    assert [e["t"] for e in p.of("phase")] == [3.0, 63.0, 123.0]
    assert p.of("story_end")[0]["t"] == 183.0
    # the held robot shows the puppeteer's white at full brightness
    assert (1.0, LightState(WHITE, 255)) in p.world.lights_log


def test_the_hello_plays_fully_before_the_first_response() -> None:
    p = play(make_tester(), touches((1.0, 3.0)))
    hello_end = p.of("behavior_end", role="hello")[0]
    assert hello_end["t"] == 5.0 and hello_end["outcome"] == "completed"
    response = p.starts("social")[0]
    assert response["t"] == 5.0


def test_a_touch_stops_the_wheels_in_the_same_tick() -> None:
    p_ticks: list[tuple[float, WheelCommand, LightState]] = []
    sc = parse_scenario(tomllib.loads(touches((1.0, 3.0), (6.0, 8.0))), "t.toml")
    world = SimWorld(sc.child_actions(random.Random(1)))
    s = Session(
        make_tester(),
        SimBody(world),
        clock=VirtualClock(),
        log=SessionLog(None),
        seed=1,
        max_seconds=10.0,
    )
    record_ticks(s, p_ticks)
    s.run()
    moving = [t for t, cmd, _ in p_ticks if not cmd.is_stopped]
    assert moving and min(moving) == 5.0  # the social response drives from 5.0 s
    at_touch = [cmd for t, cmd, _ in p_ticks if t == 6.0]
    assert at_touch[0].is_stopped
    assert not [t for t in moving if 6.0 <= t < 8.0]  # never drives while held
    assert 8.0 in moving  # the response to that touch drives at once


def test_short_touches_get_no_response_and_each_long_touch_gets_one() -> None:
    p = play(make_tester(), touches((1.0, 3.0), (10.0, 10.5), (20.0, 22.0), (30.0, 31.0)))
    responses = p.starts("social") + p.starts("creativity")
    assert [e["t"] for e in responses] == [5.0, 22.0]


def test_only_social_available_uses_social_and_neither_gives_nothing() -> None:
    p = play(make_tester(), touches((1.0, 3.0), (20.0, 22.0)), recognizer=None)
    assert len(p.starts("social")) == 2 and not p.starts("creativity")
    q = play(make_tester(social=False), touches((1.0, 3.0), (20.0, 22.0)), recognizer=None)
    assert not q.starts("social") and not q.starts("creativity")
    assert q.starts("idle")[0]["t"] == 5.0


def test_mirror_answers_the_recognised_shape() -> None:
    rec = FixedRecognizer(Shape.SPIKES)
    p = play(
        make_tester(social=False), touches((1.0, 3.0), (20.0, 23.0), shape="spikes"), recognizer=rec
    )
    (c, c2) = p.starts("creativity")
    assert c["t"] == 5.0 and c2["t"] == 23.0
    assert (c["technique"], c["shape"], c["answered_with"]) == ("mirror", "spikes", "spikes")
    assert c["name"] == "creativity.rising_action.spikes"


def test_contrast_answers_with_another_shape() -> None:
    rec = FixedRecognizer(Shape.STRAIGHT)
    spans = [(1.0, 3.0)] + [(70.0 + 10 * k, 72.0 + 10 * k) for k in range(5)]
    p = play(make_tester(social=False), touches(*spans, shape="straight"), recognizer=rec)
    climax = [e for e in p.starts("creativity") if e["phase"] == "climax"]
    assert len(climax) == 5
    assert all(e["technique"] == "contrast" and e["shape"] == "straight" for e in climax)
    assert {e["answered_with"] for e in climax} <= {"spikes", "loops"}
    assert len({e["answered_with"] for e in climax}) == 2  # random among the others


def test_no_recognised_shape_or_no_entry_means_no_creativity() -> None:
    p = play(
        make_tester(social=False),
        touches((1.0, 3.0), (20.0, 22.0)),
        recognizer=FixedRecognizer(Shape.CURVED),
    )
    assert not p.starts("creativity")  # curved has no entry in rising action


def test_shapes_are_recognised_in_3_second_windows_and_at_release() -> None:
    rec = FixedRecognizer(Shape.LOOPS)
    p = play(make_tester(recognition="windows"), touches((1.0, 8.5), shape="loops"), recognizer=rec)
    shapes = p.of("shape")
    assert [(e["t"], e["window"]) for e in shapes] == [
        (4.0, "held"),
        (7.0, "held"),
        (8.5, "release"),
    ]
    assert shapes[0]["shape"] == "loops" and shapes[0]["confidence"] == 1.0


def test_paths_do_not_pile_up_across_touches() -> None:
    rec = FixedRecognizer(Shape.SPIKES, min_points=2)
    p = play(make_tester(), touches((1.0, 2.5), (10.0, 11.5), shape="spikes"), recognizer=rec)
    assert len(p.of("shape")) == 2
    first, second = (e["points"] for e in p.of("shape"))
    assert abs(first - second) <= 3  # the second window holds only its own touch


def test_the_attention_call_plays_after_the_delay_and_the_timer_restarts() -> None:
    p = play(make_tester(social=False), touches((1.0, 3.0)))
    att = [e["t"] for e in p.starts("attention")]
    assert att[:3] == [13.0, 23.0, 33.0]
    assert p.starts("attention")[0]["trigger"] == "attention_timer"


def test_a_touch_restarts_the_attention_timer() -> None:
    p = play(make_tester(social=False), touches((1.0, 3.0), (12.0, 12.5)))
    assert [e["t"] for e in p.starts("attention")][:2] == [22.5, 32.5]


def test_idle_plays_when_nothing_else_is_due() -> None:
    p = play(make_tester(social=False), touches((1.0, 3.0)))
    idle = [e["t"] for e in p.starts("idle")]
    assert idle[:4] == [5.0, 7.0, 9.0, 11.0]
    assert p.starts("idle")[0]["trigger"] == "nothing_due"


def test_the_story_ends_with_the_goodbye_then_lights_off_and_wheels_stopped() -> None:
    p = play(make_tester(), touches((1.0, 3.0)))
    bye = p.starts("goodbye")[0]
    assert bye["t"] == 183.0
    end = p.of("session_end")[0]
    assert end["t"] == 184.0 and end["reason"] == "story_end"
    assert p.world.light == LightState(BLACK, 0.0)
    assert p.world.command.is_stopped
    assert p.result.reason == "story_end"


def test_light_behaviours_start_from_what_the_lights_show() -> None:
    ch = character(
        'name = "fade"\n[general.hello]\n'
        'blink = { kind = "instant", color = "red", seconds = 1.0, end_color = "red" }\n'
        "[general.idle]\n"
        'blink = { kind = "linear", color = "blue", brightness = 255, seconds = 2.0 }\n'
    )
    p = play(ch, touches((1.0, 3.0)), max_seconds=6.0)
    # idle starts at 4.0 from the hello's red end colour, half-way at 5.0
    mid = next(s for t, s in p.world.lights_log if t == 5.0)
    assert mid.color == Color(0.5, 0.0, 0.5) and mid.brightness == 255


def test_same_seed_and_scenario_give_the_identical_log_and_other_seeds_differ() -> None:
    from yolo_robot.scenario import find_scenario

    football = find_scenario("football")
    rec = FixedRecognizer(Shape.SPIKES)
    runs = [play("exuberant", football, seed=s, recognizer=rec) for s in (5, 5, 6)]
    a, b, c = ([{k: v for k, v in e.items()} for e in r.events] for r in runs)
    assert a == b
    assert a != c
    assert runs[0].world.trail == runs[1].world.trail


def test_played_helper_counts(tmp_log: object) -> None:
    p: Played = play(make_tester(), touches((1.0, 3.0)), max_seconds=4.0)
    assert p.result.reason == "time_limit"
    assert p.of("session_end")[0]["reason"] == "time_limit"


@pytest.mark.parametrize("name", list_characters())
def test_every_shipped_character_plays_the_football_story_to_the_end(name: str) -> None:
    from yolo_robot.scenario import find_scenario

    p = play(name, find_scenario("football"), recognizer=FixedRecognizer(Shape.STRAIGHT))
    assert p.result.reason == "story_end"
    assert p.world.light.is_off and p.world.command.is_stopped


def test_a_tap_during_the_hello_keeps_the_first_touch_response() -> None:
    p = play(make_tester(), touches((1.0, 3.0), (4.0, 4.3)))
    hello_end = p.of("behavior_end", role="hello")[0]
    assert (hello_end["t"], hello_end["outcome"]) == (4.0, "interrupted")
    responses = p.starts("social")
    assert [e["t"] for e in responses][:1] == [4.3]
    assert len([e for e in responses if e["t"] < 20]) == 1  # once, not twice


def test_a_touch_during_the_goodbye_interrupts_it_and_it_starts_again_at_release() -> None:
    p = play(make_tester(social=False), touches((1.0, 3.0), (183.5, 185.0)))
    byes = p.starts("goodbye")
    assert [e["t"] for e in byes] == [183.0, 185.0]
    assert p.of("behavior_end", role="goodbye")[0]["outcome"] == "interrupted"
    assert [e["t"] for e in p.starts("puppeteer")] == [1.0, 183.5]
    assert not p.starts("social") and not p.starts("creativity")
    assert p.of("session_end")[0]["t"] == 186.0


class Broken:
    def __init__(self, answer: object) -> None:
        self.answer = answer

    def classify(self, points: object) -> object:
        if isinstance(self.answer, Exception):
            raise self.answer
        return self.answer


@pytest.mark.parametrize("answer", [None, ("spikes", 0.9), ValueError("model file gone")])
def test_a_faulty_recogniser_is_logged_and_the_story_goes_on(answer: object) -> None:
    p = play(make_tester(), touches((1.0, 3.0), shape="spikes"), recognizer=Broken(answer))  # type: ignore[arg-type]
    errors = p.of("error")
    assert errors and errors[0]["where"] == "recognizer"
    assert p.result.reason == "story_end"


def test_characters_whose_hello_or_goodbye_never_ends_are_refused() -> None:
    from yolo_robot.behaviors import Blink
    from yolo_robot.characters import GeneralProfile
    from yolo_robot.errors import CharacterError
    from yolo_robot.planner import Planner

    with pytest.raises(CharacterError) as info:
        character(
            'name = "stuck"\n[general.goodbye]\n'
            'blink = { kind = "instant", color = "red", repetitions = 0 }\n'
        )
    assert info.value.problems == [
        "general.goodbye: repeats forever (repetitions = 0); only the puppeteer and idle "
        "behaviours may"
    ]
    forever = Blink("instant", "red", repetitions=0)
    with pytest.raises(CharacterError, match=r"general\.hello: repeats forever"):
        Planner(Character("py", GeneralProfile(hello=forever)))
    Planner(Character("ok", GeneralProfile(puppeteer=forever, idle=forever)))
