"""The original YOLO programming interface (spec §8), on top of this engine.

Scripts written for the published YOLO software (``from Core.Agent import *``) run here with
that one line changed to ``from yolo_robot.compat import *``: the same names, the same
positional signatures, the same presets. What runs underneath is this project's engine, so
the defects of spec §10 are gone — the hello plays fully before the first response, light
behaviours start from the colour shown when they start, the linear blink works, the Aloof
preset parses, and every session is logged.

Two small differences are deliberate: a preset name that does not exist is an error
(the original silently fell back to the default profile), and so is a parameter the engine
cannot honour (a negative duration, an unknown direction), raised when the behaviour is
built rather than printed and swallowed mid-story.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import replace
from enum import IntEnum
from typing import Any, ClassVar

from yolo_robot.behaviors import NOTHING, Behavior, Blink, Composed, Move
from yolo_robot.characters.model import Character
from yolo_robot.characters.model import CreativityProfile as _CreativityProfile
from yolo_robot.characters.model import GeneralProfile as _GeneralProfile
from yolo_robot.characters.model import PhaseProfile as _PhaseProfile
from yolo_robot.characters.model import SocialProfile as _SocialProfile
from yolo_robot.characters.slots import default
from yolo_robot.color import BLACK, parse_brightness
from yolo_robot.color import Color as _EngineColor
from yolo_robot.errors import BehaviorError
from yolo_robot.events import EndReason
from yolo_robot.hooks import Hooks
from yolo_robot.vocab import Direction, Profile, Role, Shape, Technique

__all__ = [
    "PRESETS",
    "Agent",
    "BlinkBehaviorEaseIn",
    "BlinkBehaviorEaseInOut",
    "BlinkBehaviorEaseOut",
    "BlinkBehaviorInstant",
    "BlinkBehaviorLinear",
    "Color",
    "ColorBrightness",
    "ComposedBehavior",
    "Control",
    "CreativityProfile",
    "GeneralProfile",
    "MoveBehaviorCircle",
    "MoveBehaviorCurved",
    "MoveBehaviorEcho",
    "MoveBehaviorForwardAndBack",
    "MoveBehaviorLoops",
    "MoveBehaviorRect",
    "MoveBehaviorSpikes",
    "MoveBehaviorStraight",
    "MovementDirection",
    "PersonalityProfile",
    "ShapeType",
    "SocialProfile",
    "StoryArc",
    "StoryArcBehaviorType",
]


# -- enumerations (the original's values) --------------------------------------------------
class ColorBrightness(IntEnum):
    """Brightness levels of the LED jewel, of 255."""

    NONE = 0
    LOW = 120
    MEDIUM = 180
    HIGH = 255


class ShapeType(IntEnum):
    """Movement shapes; scripts use them as int keys: ``{e: b for e in map(int, ShapeType)}``."""

    NONE = 0
    SPIKES = 1
    CURVED = 2
    LOOPS = 3
    STRAIGHT = 4
    RECT = 5
    CIRCLE = 6
    FORWARD_AND_BACK = 7


class MovementDirection(IntEnum):
    NONE = 0
    FORWARD = 1
    REVERSE = 2
    ALTERNATING = 3


class StoryArc(IntEnum):
    """Story-arc phases in story order."""

    NONE = 0
    RISING_ACTION = 1
    CLIMAX = 2
    FALLING_ACTION = 3


class StoryArcBehaviorType(IntEnum):
    """Creativity technique of a phase."""

    NONE = 0
    MIRROR = 1
    CONTRAST = 2


def _shape(key: object) -> Shape | None:
    """A map key of a creativity dict as an engine shape (None for ShapeType.NONE)."""
    if isinstance(key, Shape):
        return None if key is Shape.NONE else key
    if isinstance(key, str):
        s = Shape.parse(key)
        return None if s is Shape.NONE else s
    if isinstance(key, int) and not isinstance(key, bool):
        try:
            member = ShapeType(key)
        except ValueError:
            raise BehaviorError(f"{key!r} is not a ShapeType") from None
        return None if member is ShapeType.NONE else Shape.parse(member.name)
    raise BehaviorError(f"{key!r} is not a ShapeType")


def _direction(value: object) -> Direction:
    if isinstance(value, Direction):
        return value
    if isinstance(value, str):
        return Direction.parse(value)
    if isinstance(value, int) and not isinstance(value, bool) and value in (1, 2, 3):
        return Direction.parse(MovementDirection(value).name)
    raise BehaviorError(f"{value!r} is not a MovementDirection (FORWARD, REVERSE, ALTERNATING)")


def _technique(value: object) -> Technique:
    if isinstance(value, Technique):
        return value
    if isinstance(value, str):
        return Technique.parse(value)
    if isinstance(value, int) and not isinstance(value, bool) and value in (1, 2):
        return Technique.parse(StoryArcBehaviorType(value).name)
    raise BehaviorError(f"{value!r} is not a StoryArcBehaviorType (MIRROR, CONTRAST)")


# -- colours ---------------------------------------------------------------------------------
#: Colour names as the ``colour`` package the original used understands them (web colours):
#: note that "green" is the web's dark green, not the LED's full green ("lime").
WEB_COLORS: dict[str, str] = {
    "black": "#000000",
    "silver": "#c0c0c0",
    "gray": "#808080",
    "grey": "#808080",
    "white": "#ffffff",
    "maroon": "#800000",
    "red": "#ff0000",
    "purple": "#800080",
    "fuchsia": "#ff00ff",
    "magenta": "#ff00ff",
    "green": "#008000",
    "lime": "#00ff00",
    "olive": "#808000",
    "yellow": "#ffff00",
    "navy": "#000080",
    "blue": "#0000ff",
    "teal": "#008080",
    "aqua": "#00ffff",
    "cyan": "#00ffff",
    "orange": "#ffa500",
    "pink": "#ffc0cb",
    "brown": "#a52a2a",
    "gold": "#ffd700",
    "violet": "#ee82ee",
    "indigo": "#4b0082",
    "turquoise": "#40e0d0",
}


class Color:
    """A colour as the ``colour`` package made it: ``Color(rgb=(r, g, b))``, each 0–1.

    Also ``Color("red")`` (web colour names, as that package reads them), ``Color("#ff0000")``
    and ``Color(hex="#ff0000")``; exposes ``red``, ``green``, ``blue``, ``rgb`` and ``hex``.

    Args:
        color: a web colour name, ``#rrggbb``, (r, g, b) from 0 to 1 or a colour.
        rgb: (r, g, b), each 0–1, as the ``colour`` package takes it.
        hex: ``#rrggbb``.
    """

    def __init__(
        self,
        color: object = None,
        *,
        rgb: Iterable[float] | None = None,
        hex: str | None = None,  # the colour package's keyword (shadows hex() here only)
    ) -> None:
        if rgb is not None:
            value: object = tuple(rgb)
        elif hex is not None:
            value = hex
        elif color is None:
            value = (0.0, 0.0, 0.0)
        elif isinstance(color, str) and not color.strip().startswith("#"):
            key = color.strip().lower().replace(" ", "")
            if key not in WEB_COLORS:
                raise BehaviorError(
                    f"{color!r} is not a colour name known here: use Color(rgb=(r, g, b)), "
                    f"'#rrggbb', or one of {', '.join(sorted(WEB_COLORS))}"
                )
            value = WEB_COLORS[key]
        else:
            value = color.rgb if hasattr(color, "rgb") else color
        try:
            self._color = _EngineColor.parse(value)
        except ValueError as exc:
            raise BehaviorError(str(exc)) from None

    @property
    def red(self) -> float:
        return self._color.red

    @property
    def green(self) -> float:
        return self._color.green

    @property
    def blue(self) -> float:
        return self._color.blue

    @property
    def rgb(self) -> tuple[float, float, float]:
        return self._color.rgb

    def get_rgb(self) -> tuple[float, float, float]:
        return self._color.rgb

    @property
    def hex(self) -> str:
        return self._color.hex()

    def to_engine(self) -> _EngineColor:
        """The engine's colour with the same channels."""
        return self._color

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Color):
            return self._color == other._color
        if isinstance(other, _EngineColor):
            return self._color == other
        return NotImplemented

    def __hash__(self) -> int:
        return hash(self._color)

    def __repr__(self) -> str:
        return f"Color(rgb={self.rgb!r})"


def _color(value: object) -> _EngineColor:
    """Any colour a script may pass (ours, the colour package's, a tuple, a name)."""
    if value is None:
        return BLACK
    if isinstance(value, _EngineColor):
        return value
    if isinstance(value, Color):
        return value.to_engine()
    return Color(value).to_engine()


def _brightness(value: object) -> float:
    """A brightness: a ColorBrightness, a number 0–255 or a level name."""
    try:
        return parse_brightness(value)
    except ValueError as exc:
        raise BehaviorError(str(exc)) from None


def _count(value: object) -> int:
    """Repetitions; the original presets pass whole floats (``3.0``), which mean 3."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, int) and not isinstance(value, bool):
        return value
    raise BehaviorError(f"repetitions must be a whole number ≥ 0, got {value!r}")


# -- the control reference -------------------------------------------------------------------
class Control:
    """What ``agent.getControlRef()`` returns; behaviours take it first.

    In the original it drove the hardware; here behaviours are pure and the session owns
    the body, so it is only a token kept for the scripts' signatures.
    """

    def __repr__(self) -> str:
        return "Control()"


# -- behaviours ------------------------------------------------------------------------------
class _BlinkBehavior(Blink):
    """A light animation: ``(control, color, brightness, repetitions, duration, endColor)``."""

    kind_name: ClassVar[str]

    def __init__(
        self,
        control: object,
        color: object,
        brightness: float | str,
        repetitions: float,
        duration: float,
        endColor: object = None,  # noqa: N803 - the original's keyword
    ) -> None:
        """The original's positional arguments.

        Args:
            control: the control reference (``agent.getControlRef()``), taken first as in the
                original.
            color: the colour (a `Color`, a name or ``#rrggbb``).
            brightness: a ``ColorBrightness``, a level name or a number 0–255.
            repetitions: how many times (a whole number; ``3.0`` is 3); 0 repeats until interrupted.
            duration: seconds of one repetition.
            endColor: the colour left when it ends; None: black.
        """
        self.control = control
        super().__init__(
            self.kind_name,
            _color(color),
            _brightness(brightness),
            _count(repetitions),
            duration,
            _color(endColor),
        )


class BlinkBehaviorInstant(_BlinkBehavior):
    """The colour for 90 % of each repetition, the end colour for the last 10 %."""

    kind_name = "instant"


class BlinkBehaviorLinear(_BlinkBehavior):
    """A linear fade from what the lights show to the colour (broken in the original)."""

    kind_name = "linear"


class BlinkBehaviorEaseIn(_BlinkBehavior):
    """An ease-in-sine fade to the colour."""

    kind_name = "ease_in"


class BlinkBehaviorEaseOut(_BlinkBehavior):
    """From the colour down to black along the ease-in-sine curve."""

    kind_name = "ease_out"


class BlinkBehaviorEaseInOut(_BlinkBehavior):
    """Ease in to the colour over the first half, out to black over the second."""

    kind_name = "ease_in_out"


class _MoveBehavior(Move):
    """A movement: ``(control, speed, direction, repetitions, duration)``; speed in percent,
    clipped to 90 as the original did."""

    shape_name: ClassVar[str]

    def __init__(
        self,
        control: object,
        speed: float,
        direction: object,
        repetitions: float,
        duration: float,
    ) -> None:
        """The original's positional arguments.

        Args:
            control: the control reference (``agent.getControlRef()``), taken first as in the
                original.
            speed: percent of the wheels' top speed (clipped to 90).
            direction: a ``MovementDirection`` (FORWARD, REVERSE, ALTERNATING) or its name.
            repetitions: how many times (a whole number; ``3.0`` is 3); 0 repeats until interrupted.
            duration: seconds of one repetition.
        """
        self.control = control
        super().__init__(
            self.shape_name, speed, _direction(direction), _count(repetitions), duration
        )


class MoveBehaviorStraight(_MoveBehavior):
    """A straight run."""

    shape_name = "straight"


class MoveBehaviorSpikes(_MoveBehavior):
    """A zig-zag: (1, 1), (1, −1)."""

    shape_name = "spikes"


class MoveBehaviorRect(_MoveBehavior):
    """A square wave (battlements), not a closed rectangle."""

    shape_name = "rect"


class MoveBehaviorCircle(_MoveBehavior):
    """A full circle in 24 steps."""

    shape_name = "circle"


class MoveBehaviorLoops(_MoveBehavior):
    """A row of curls: a circle with a drift."""

    shape_name = "loops"


class MoveBehaviorCurved(_MoveBehavior):
    """A sine wave, two periods."""

    shape_name = "curved"


class MoveBehaviorForwardAndBack(_MoveBehavior):
    """Out and back."""

    shape_name = "forward_and_back"


class MoveBehaviorEcho(_MoveBehavior):
    """New here: replay the path the child just made (see ``yolo_robot.behaviors.echo``)."""

    shape_name = "echo"


class ComposedBehavior(Composed):
    """Behaviours run at the same time: ``ComposedBehavior(control, [b1, b2])``.

    Args:
        control: the control reference (``agent.getControlRef()``), taken first as in the original.
        behaviorList: the behaviours to run together.
    """

    def __init__(self, control: object, behaviorList: Iterable[Behavior] = ()) -> None:  # noqa: N803
        self.control = control
        self.behaviorList = list(behaviorList)
        for b in self.behaviorList:
            if not isinstance(b, Behavior):
                raise BehaviorError(f"{b!r} is not a behaviour")
        super().__init__(self.behaviorList)


def _behavior(value: object) -> Behavior:
    if value is None:
        return NOTHING
    if isinstance(value, Behavior):
        return value
    raise BehaviorError(f"{value!r} is not a behaviour")


# -- profiles (the original's positional signatures and attribute names) --------------------
class GeneralProfile:
    """Hello, goodbye, puppeteer and idle behaviours, and the minimum touch time.

    Args:
        name: the profile's name.
        helloBehavior: played at the first touch; None: nothing.
        goodbyeBehavior: played when the story ends; None: nothing.
        pupeteerBehavior: played while the child holds the robot (the original's
            spelling; ``puppeteerBehavior`` reads it too); None: nothing.
        idleBehavior: played while nobody touches it; None: nothing.
        minimumTouchTimeInSeconds: a shorter touch gets no answer.
    """

    def __init__(
        self,
        name: str,
        helloBehavior: Behavior | None,  # noqa: N803 - the original's names
        goodbyeBehavior: Behavior | None,  # noqa: N803
        pupeteerBehavior: Behavior | None,  # noqa: N803
        idleBehavior: Behavior | None,  # noqa: N803
        minimumTouchTimeInSeconds: float = default("general.minimum_touch_seconds"),  # noqa: N803
    ) -> None:
        self.name = name
        self.helloBehavior = helloBehavior
        self.goodbyeBehavior = goodbyeBehavior
        self.pupeteerBehavior = pupeteerBehavior
        self.idleBehavior = idleBehavior
        self.minimumTouchTimeInSeconds = minimumTouchTimeInSeconds

    @property
    def puppeteerBehavior(self) -> Behavior | None:  # noqa: N802 - spelt right, for new scripts
        return self.pupeteerBehavior

    def to_profile(self) -> _GeneralProfile:
        """The engine's general profile with the same behaviours."""
        t = self.minimumTouchTimeInSeconds
        if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t) or t < 0:
            raise BehaviorError(f"minimumTouchTimeInSeconds must be ≥ 0, got {t!r}")
        return _GeneralProfile(
            hello=_behavior(self.helloBehavior),
            goodbye=_behavior(self.goodbyeBehavior),
            puppeteer=_behavior(self.pupeteerBehavior),
            idle=_behavior(self.idleBehavior),
            minimum_touch_seconds=float(t),
            name=self.name,
        )


class SocialProfile:
    """The attention call, its delay without touch, and the social behaviours.

    Args:
        name: the profile's name.
        attentionCallBehavior: played to call the child back; None: nothing.
        attentionCallBehaviorDelayInSeconds: seconds without a touch before the call.
        socialBehaviorList: the friendly moves a touch may get instead of a shape answer.
    """

    def __init__(
        self,
        name: str,
        attentionCallBehavior: Behavior | None,  # noqa: N803 - the original's names
        attentionCallBehaviorDelayInSeconds: float = default("social.attention_delay"),  # noqa: N803
        socialBehaviorList: Iterable[Behavior] = (),  # noqa: N803
    ) -> None:
        self.name = name
        self.attentionCallBehavior = attentionCallBehavior
        self.attentionCallBehaviorDelayInSeconds = attentionCallBehaviorDelayInSeconds
        self.socialBehaviorList = list(socialBehaviorList)

    def to_profile(self) -> _SocialProfile:
        """The engine's social profile (empty behaviours dropped, as the files do)."""
        delay = self.attentionCallBehaviorDelayInSeconds
        if isinstance(delay, bool) or not isinstance(delay, int | float) or not delay > 0:
            raise BehaviorError(f"attentionCallBehaviorDelayInSeconds must be > 0, got {delay!r}")
        listed = tuple(_behavior(b) for b in self.socialBehaviorList)
        return _SocialProfile(
            attention=_behavior(self.attentionCallBehavior),
            attention_delay=float(delay),
            behaviors=tuple(b for b in listed if not b.is_empty),
            name=self.name,
        )


#: The name older scripts of the original used for the social profile.
PersonalityProfile = SocialProfile


def _phase(
    minutes: float, responses: Mapping[Any, Behavior] | None, technique: object
) -> _PhaseProfile:
    if isinstance(minutes, bool) or not isinstance(minutes, int | float) or minutes < 0:
        raise BehaviorError(f"phase minutes must be ≥ 0, got {minutes!r}")
    mapped: dict[Shape, Behavior] = {}
    for key, behavior in (responses or {}).items():
        shape = _shape(key)
        b = _behavior(behavior)
        if shape is not None and not b.is_empty:
            mapped[shape] = b
    return _PhaseProfile(minutes=float(minutes), technique=_technique(technique), responses=mapped)


class CreativityProfile:
    """Minutes, shape → behaviour map and technique for each of the three phases.

    Args:
        name: the profile's name.
        risingActionTimeInMinutes: how long the rising action lasts.
        risingActionBehaviorDict: its answer to each shape (`Shape` or the original's names).
        risingActionBehaviorType: its technique, mirror or contrast.
        climaxTimeInMinutes: how long the climax lasts.
        climaxBehaviorDict: its answer to each shape.
        climaxBehaviorType: its technique.
        fallingActionTimeInMinutes: how long the falling action lasts.
        fallingActionBehaviorDict: its answer to each shape.
        fallingActionBehaviorType: its technique.
    """

    def __init__(
        self,
        name: str,
        risingActionTimeInMinutes: float,  # noqa: N803 - the original's names
        risingActionBehaviorDict: Mapping[Any, Behavior],  # noqa: N803
        risingActionBehaviorType: object,  # noqa: N803
        climaxTimeInMinutes: float,  # noqa: N803
        climaxBehaviorDict: Mapping[Any, Behavior],  # noqa: N803
        climaxBehaviorType: object,  # noqa: N803
        fallingActionTimeInMinutes: float,  # noqa: N803
        fallingActionBehaviorDict: Mapping[Any, Behavior],  # noqa: N803
        fallingActionBehaviorType: object,  # noqa: N803
    ) -> None:
        self.name = name
        self.risingActionTimeInMinutes = risingActionTimeInMinutes
        self.risingActionBehaviorDict = risingActionBehaviorDict
        self.risingActionBehaviorType = risingActionBehaviorType
        self.climaxTimeInMinutes = climaxTimeInMinutes
        self.climaxBehaviorDict = climaxBehaviorDict
        self.climaxBehaviorType = climaxBehaviorType
        self.fallingActionTimeInMinutes = fallingActionTimeInMinutes
        self.fallingActionBehaviorDict = fallingActionBehaviorDict
        self.fallingActionBehaviorType = fallingActionBehaviorType

    def to_profile(self) -> _CreativityProfile:
        """The engine's creativity profile; ``ShapeType.NONE`` keys are dropped."""
        return _CreativityProfile(
            rising_action=_phase(
                self.risingActionTimeInMinutes,
                self.risingActionBehaviorDict,
                self.risingActionBehaviorType,
            ),
            climax=_phase(
                self.climaxTimeInMinutes, self.climaxBehaviorDict, self.climaxBehaviorType
            ),
            falling_action=_phase(
                self.fallingActionTimeInMinutes,
                self.fallingActionBehaviorDict,
                self.fallingActionBehaviorType,
            ),
            name=self.name,
        )


# -- presets ---------------------------------------------------------------------------------
#: Preset names ``Agent.interact`` accepts, per profile, and the shipped file behind each.
PRESETS: dict[str, dict[str, str]] = {
    Profile.GENERAL: {
        "EXUBERANT": "exuberant",
        "HARMONIOUS": "harmonious",
        "ALOOF": "aloof",
        "NEUTRAL": "neutral",
    },
    Profile.SOCIAL: {"EXUBERANT": "exuberant", "HARMONIOUS": "harmonious", "ALOOF": "aloof"},
    Profile.CREATIVITY: {
        "EXUBERANT": "exuberant",
        "HARMONIOUS": "harmonious",
        "ALOOF": "aloof",
        "NEUTRAL": "neutral",
    },
}

#: Idle colour of the general profile when a script gives none (spec §6).
DEFAULT_IDLE_COLOR = (0.1, 0.1, 0.1)


def _preset(kind: Profile, name: str) -> Character:
    from yolo_robot.characters import find_character

    table = PRESETS[kind]
    key = name.strip().upper()
    if key not in table:
        raise ValueError(
            f"{name!r} is not a {kind} preset: use one of {', '.join(table)} or a profile"
        )
    return find_character(table[key])


def default_general() -> _GeneralProfile:
    """The general profile when none is given: the presets' hello, goodbye and puppeteer,
    and a dim grey idle."""
    neutral = _preset(Profile.GENERAL, "NEUTRAL").general
    blink = Blink("ease_in_out", DEFAULT_IDLE_COLOR, "high", 1, 2.0, BLACK)
    idle = Composed([blink], name=Role.IDLE.value)
    return replace(neutral, idle=idle, name="default")


def _general(value: object) -> _GeneralProfile:
    if value is None:
        return default_general()
    if isinstance(value, str):
        return _preset(Profile.GENERAL, value).general
    if isinstance(value, GeneralProfile):
        return value.to_profile()
    if isinstance(value, _GeneralProfile):
        return value
    raise TypeError(f"generalProfile must be a GeneralProfile or a preset name, got {value!r}")


def _social(value: object) -> _SocialProfile:
    if value is None:
        return _SocialProfile(name="default")
    if isinstance(value, str):
        if value.strip().upper() == "NEUTRAL":  # the original fell back to the default here
            return _SocialProfile(name="NEUTRAL")
        return _preset(Profile.SOCIAL, value).social
    if isinstance(value, SocialProfile):
        return value.to_profile()
    if isinstance(value, _SocialProfile):
        return value
    raise TypeError(f"socialProfile must be a SocialProfile or a preset name, got {value!r}")


def _creativity(value: object) -> _CreativityProfile:
    if value is None:
        return _CreativityProfile(name="default")
    if isinstance(value, str):
        return _preset(Profile.CREATIVITY, value).creativity
    if isinstance(value, CreativityProfile):
        return value.to_profile()
    if isinstance(value, _CreativityProfile):
        return value
    raise TypeError(
        f"creativityProfile must be a CreativityProfile or a preset name, got {value!r}"
    )


# -- the agent -------------------------------------------------------------------------------
class Agent:
    """The robot as the original scripts know it: ``Agent(name)``, then ``interact(...)``.

    ``agent.hooks`` takes event hooks (see ``yolo_robot.hooks``); after ``interact``
    returns, ``agent.session`` holds the session that ran (its log records, its body).

    Args:
        name: the robot's (and the character's) name.
    """

    def __init__(self, name: str) -> None:
        self.name = name
        self.control = Control()
        self.hooks = Hooks()
        self.session: Any = None
        self.world: Any = None
        self.result: Any = None

    def getControlRef(self) -> Control:  # noqa: N802 - the original's name
        """The reference behaviours are built with."""
        return self.control

    #: Older scripts of the original called it the body reference.
    getBodyRef = getControlRef  # noqa: N815

    def character(
        self,
        generalProfile: object = None,  # noqa: N803 - the original's keywords
        socialProfile: object = None,  # noqa: N803
        creativityProfile: object = None,  # noqa: N803
    ) -> Character:
        """The modern `Character` these profiles make.

        Args:
            generalProfile: a `GeneralProfile` or a preset's name; None: the default.
            socialProfile: a `PersonalityProfile` or a preset's name; None: the default.
            creativityProfile: a `CreativityProfile` or a preset's name; None: the default.
        """
        return Character(
            name=self.name,
            general=_general(generalProfile),
            social=_social(socialProfile),
            creativity=_creativity(creativityProfile),
            source="compat",
        )

    def interact(
        self,
        generalProfile: object = None,  # noqa: N803 - the original's keywords
        socialProfile: object = None,  # noqa: N803
        creativityProfile: object = None,  # noqa: N803
        personalityProfile: object = None,  # noqa: N803 - older name of socialProfile
    ) -> Any:
        """Play one story with these profiles (objects, preset names, or omitted).

        Blocks until the story ends or Ctrl-C, then the lights are off; the body, clock
        and simulated child come from the ``YOLO_ROBOT_*`` environment variables
        (``yolo_robot.launch``). Returns the session's result.

        Args:
            generalProfile: a `GeneralProfile` or a preset's name; None: the default.
            socialProfile: a `PersonalityProfile` or a preset's name; None: the default.
            creativityProfile: a `CreativityProfile` or a preset's name; None: the default.
            personalityProfile: the older name of ``socialProfile``.
        """
        from yolo_robot.launch import interact

        social = socialProfile if socialProfile is not None else personalityProfile
        character = self.character(generalProfile, social, creativityProfile)
        ran = interact(character, hooks=self.hooks)
        self.session, self.world, self.result = ran.session, ran.world, ran.result
        if ran.result.reason in (EndReason.INTERRUPTED, EndReason.SIGINT):
            print("Current interaction finished due to user input!", flush=True)
        return ran.result
