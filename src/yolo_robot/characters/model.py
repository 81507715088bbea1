"""Profiles and characters as plain data (spec §4): what a character is, not how it runs.

The classes' fields are the slots of ``characters.slots`` (a slot's `attribute`: its last
key, or its ``field_name``); their defaults and checks come from there, so Python and files
agree.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from yolo_robot.behaviors import NOTHING, Behavior, Composed
from yolo_robot.characters.slots import (
    CHARACTER_NAME,
    DESCRIPTION,
    NAME,
    PROFILE_NAME,
    default,
    phase_table,
    played_slots,
    table_slots,
)
from yolo_robot.characters.slots import slot as slot_at
from yolo_robot.checks import MAX_STORY_SECONDS, Invalid
from yolo_robot.errors import BehaviorError, CharacterError
from yolo_robot.vocab import Phase, Profile, RecognitionMode, Shape, Technique

__all__ = [
    "Character",
    "CreativityProfile",
    "GeneralProfile",
    "PhaseProfile",
    "SocialProfile",
    "behavior_catalogue",
    "creative_candidates",
]


def story_problem(total_seconds: float) -> str | None:
    """What is wrong with a story this long (the phases together), if anything."""
    if total_seconds > MAX_STORY_SECONDS:
        return (
            f"the story lasts {total_seconds / 60:g} minutes (the three phases together): "
            f"at most {MAX_STORY_SECONDS / 60:g}"
        )
    return None


def _checked(obj: object, name: str, parse: Any) -> None:
    """Replace ``obj.name`` by its parsed value, or raise as a file would be refused."""
    try:
        object.__setattr__(obj, name, parse(getattr(obj, name)))
    except (Invalid, ValueError) as exc:
        raise CharacterError(type(obj).__name__, [f"{name}: {exc}"]) from None


def _check_slots(obj: object, table: str) -> None:
    """Check and type the fields of a profile from its table's slots: a value by the
    parser a file's is read with, a behaviour (or a list of them) as one behaviour."""
    for slot in table_slots(table):
        value = getattr(obj, slot.attribute)
        if slot.kind == "value":
            _checked(obj, slot.attribute, slot.parse)
        elif slot.kind == "behaviour":
            object.__setattr__(obj, slot.attribute, as_behavior(value, slot.path))
        elif slot.kind == "behaviours":
            listed = tuple(as_behavior(b, f"{slot.path}[{i}]") for i, b in enumerate(value))
            object.__setattr__(obj, slot.attribute, listed)
        else:
            object.__setattr__(obj, slot.attribute, _freeze(value, slot.key))


#: One phase's table: the fields of `PhaseProfile` (every phase has the same slots).
_PHASE = phase_table(Phase.RISING_ACTION)


@dataclass(frozen=True)
class GeneralProfile:
    """Behaviours every character has, and how long a touch must last to get an answer.

    The slots, their defaults and their words in files are declared once, in
    `yolo_robot.characters.slots.SLOTS`.

    Attributes:
        hello: played at the first touch of a story.
        goodbye: played when the story ends.
        puppeteer: played while the child holds the robot.
        idle: played while nobody touches it.
        minimum_touch_seconds: a shorter touch gets no answer.
        name: the profile's name (the original's scripts name each profile).
        recognition: what the answer after a release recognises: ``gesture`` (the touch's
            whole path) or ``windows`` (the original's 3 s windows and the rest, to
            replicate the published study).
    """

    hello: Behavior = NOTHING
    goodbye: Behavior = NOTHING
    puppeteer: Behavior = NOTHING
    idle: Behavior = NOTHING
    minimum_touch_seconds: float = default("general.minimum_touch_seconds")
    name: str = Profile.GENERAL.value
    recognition: RecognitionMode = default("general.recognition")  # noqa: RUF009 - an enum member

    def __post_init__(self) -> None:
        _check_slots(self, Profile.GENERAL)
        _checked(self, NAME, PROFILE_NAME)


@dataclass(frozen=True)
class SocialProfile:
    """The attention call (after a delay without touch) and the social responses.

    Attributes:
        attention: played to call the child back after ``attention_delay`` untouched.
        attention_delay: seconds without a touch before the attention call.
        behaviors: the friendly moves a touch may get instead of a shape answer.
        name: the profile's name.
    """

    attention: Behavior = NOTHING
    attention_delay: float = default("social.attention_delay")
    behaviors: tuple[Behavior, ...] = ()
    name: str = Profile.SOCIAL.value

    def __post_init__(self) -> None:
        _check_slots(self, Profile.SOCIAL)
        _checked(self, NAME, PROFILE_NAME)


def as_behavior(value: object, where: str) -> Behavior:
    """A behaviour, or a list of them run together (the files' arrays): one obvious form."""
    if isinstance(value, Behavior):
        return value
    if isinstance(value, list | tuple) and all(isinstance(v, Behavior) for v in value):
        return Composed(value)
    raise BehaviorError(f"{where}: expected a behaviour or a list of behaviours, got {value!r}")


def _freeze(m: Mapping[Shape, Behavior], where: str) -> Mapping[Shape, Behavior]:
    return MappingProxyType(
        {Shape.parse(k): as_behavior(v, f"{where}.{k}") for k, v in dict(m).items()}
    )


@dataclass(frozen=True)
class PhaseProfile:
    """One story-arc phase: its length, its technique, and shape → response.

    Attributes:
        minutes: how long the phase lasts.
        technique: mirror (answer a shape with its own entry) or contrast (with another's).
        responses: the answer to each shape (``Shape.EVERY`` answers them all).
    """

    minutes: float = default(f"{_PHASE}.minutes")
    technique: Technique = default(f"{_PHASE}.technique")  # noqa: RUF009 - an enum member
    responses: Mapping[Shape, Behavior] = field(default_factory=dict)

    def __post_init__(self) -> None:
        _check_slots(self, _PHASE)


@dataclass(frozen=True)
class CreativityProfile:
    """The three phases of the story arc, in order, and how often a shape gets its answer.

    Attributes:
        rising_action: the first phase.
        climax: the second.
        falling_action: the third.
        name: the profile's name.
        creative_share: when a touch could be answered both ways (a social behaviour and a
            creative answer to its shape), the chance that the answer is the creative one.
    """

    rising_action: PhaseProfile = field(default_factory=PhaseProfile)
    climax: PhaseProfile = field(default_factory=PhaseProfile)
    falling_action: PhaseProfile = field(default_factory=PhaseProfile)
    name: str = Profile.CREATIVITY.value
    creative_share: float = default("creativity.creative_share")

    def __post_init__(self) -> None:
        _checked(self, NAME, PROFILE_NAME)
        _check_slots(self, Profile.CREATIVITY)
        for p in Phase.story():
            if not isinstance(getattr(self, p.value), PhaseProfile):
                raise CharacterError(
                    "CreativityProfile",
                    [f"{p.value}: expected a PhaseProfile, got {getattr(self, p.value)!r}"],
                )
        too_long = story_problem(self.total_seconds)
        if too_long is not None:
            raise CharacterError("CreativityProfile", [too_long])

    def phase(self, phase: Phase) -> PhaseProfile:
        """The profile of one phase of the story.

        Args:
            phase: a phase of the story (not ``Phase.NONE``).
        """
        if phase is Phase.RISING_ACTION:
            return self.rising_action
        if phase is Phase.CLIMAX:
            return self.climax
        if phase is Phase.FALLING_ACTION:
            return self.falling_action
        raise ValueError(f"no profile for phase {phase}")

    @property
    def total_seconds(self) -> float:
        return 60.0 * sum(self.phase(p).minutes for p in Phase.story())

    def phase_at(self, story_seconds: float) -> Phase | None:
        """The phase at a story time, or None once the story is over.

        Args:
            story_seconds: seconds since the story began (the hello).
        """
        r = 60.0 * self.rising_action.minutes
        if story_seconds < r - 1e-9:
            return Phase.RISING_ACTION
        c = r + 60.0 * self.climax.minutes
        if story_seconds < c - 1e-9:
            return Phase.CLIMAX
        if story_seconds < c + 60.0 * self.falling_action.minutes - 1e-9:
            return Phase.FALLING_ACTION
        return None

    def phase_start(self, phase: Phase) -> float:
        """Story seconds at which a phase begins (``math.inf`` for ``Phase.NONE``).

        Args:
            phase: the phase.
        """
        edge = 0.0
        for p in Phase.story():
            if p is phase:
                return edge
            edge += 60.0 * self.phase(p).minutes
        return math.inf


@dataclass(frozen=True)
class Character:
    """A named robot personality: the three profiles together.

    Attributes:
        name: the character's name, as the panel and the logs show it.
        general: its general profile.
        social: its social profile.
        creativity: its creativity profile.
        description: a sentence or two for the people who choose it.
        source: where it was read from (a file's path), or "" when built in Python.
    """

    name: str
    general: GeneralProfile = field(default_factory=GeneralProfile)
    social: SocialProfile = field(default_factory=SocialProfile)
    creativity: CreativityProfile = field(default_factory=CreativityProfile)
    description: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        _checked(self, NAME, CHARACTER_NAME)
        _checked(self, "description", DESCRIPTION)
        for part, kind in zip(Profile, _PROFILE_CLASSES, strict=True):
            if not isinstance(getattr(self, part), kind):
                got = getattr(self, part)
                raise CharacterError(
                    "Character", [f"{part}: expected a {kind.__name__}, got {got!r}"]
                )

    def creative_answers(self, phase: Phase, shape: Shape) -> tuple[tuple[Shape, Behavior], ...]:
        """The creative answers the planner chooses from for ``shape`` drawn in ``phase``:
        (the shape whose behaviour plays, that behaviour), in shape order; empty when the
        touch can only get a friendly move (or nothing).

        The one rule, for the planner and ``yolo-robot check``: a shape gets a creative
        answer only when the phase has an entry for it (the original's rule, spec §5.6, so
        a replication stays exact): mirror plays that entry, contrast one of the other
        shapes' entries. A shape without an entry is one the character does not answer with
        a shape, whatever the technique (``responses.every`` answers them all). With
        ``creative_share = 0`` and social behaviours, no touch gets a creative answer.

        Args:
            phase: the phase the shape was drawn in.
            shape: the shape recognised.
        """
        if shape is Shape.NONE or phase is Phase.NONE:
            return ()
        if self.creativity.creative_share == 0 and self.social.behaviors:
            return ()
        return tuple(creative_candidates(self.creativity.phase(phase), shape)[1])

    def unanswered(self) -> list[tuple[Shape, tuple[Phase, ...]]]:
        """Each drawable shape that gets no creative answer in some phase, with those phases
        (by `creative_answers`): what ``yolo-robot check`` warns about."""
        found = []
        for shape in Shape.drawable():
            phases = tuple(p for p in Phase.story() if not self.creative_answers(p, shape))
            if phases:
                found.append((shape, phases))
        return found

    def behaviors(self) -> list[tuple[str, Behavior]]:
        """Every behaviour slot of the character with its key path in a character file."""
        found: list[tuple[str, Behavior]] = []
        for slot in played_slots():
            value = self.at(slot.path)
            if slot.kind == "behaviour":
                found.append((slot.path, value))
            elif slot.kind == "behaviours":
                found += [(f"{slot.path}[{i}]", b) for i, b in enumerate(value)]
            else:
                found += [(f"{slot.path}.{s.value}", b) for s, b in value.items()]
        return found

    def at(self, path: str) -> Any:
        """The value of a slot: its tables are the profiles, its key names a field.

        Args:
            path: the slot's path in `characters.slots.SLOTS` (``general.hello``).
        """
        *tables, _ = path.split(".")
        value: Any = self
        for key in tables:
            value = getattr(value, key)
        return getattr(value, slot_at(path).attribute)

    def problems(self) -> list[str]:
        """What makes this character unplayable, each with its key path (empty if none).

        Only the puppeteer (ended by the release) and the idle behaviour (replaced by
        whatever is due) may repeat forever: anything else that never ends would keep the
        robot from answering, or the story from ending.
        """
        found = []
        for path, behavior in self.behaviors():
            if path not in _MAY_REPEAT and math.isinf(behavior.total_duration):
                found.append(
                    f"{path}: repeats forever (repetitions = 0); only the puppeteer and idle "
                    "behaviours may"
                )
        return found

    def warnings(self) -> list[str]:
        """What is playable but unsafe, each with its key path: lights flashing brightly
        faster than three times a second (``behaviors.safety``). The designer and
        ``yolo-robot check`` both show these."""
        from yolo_robot.behaviors.safety import flash_warnings

        seen: dict[int, str] = {}
        out: list[str] = []
        for path, behavior in self.behaviors():
            if id(behavior) in seen:  # one ``responses.every``: one warning, at its first shape
                continue
            seen[id(behavior)] = path
            out += flash_warnings(behavior, path)
        return out + self._length_warnings()

    def _length_warnings(self) -> list[str]:
        """Answers that outlast their part of the story, and behaviours that outlast the
        whole story (1000 repetitions of 1 s): playable, but surely not what was meant."""
        out: list[str] = []
        story = self.creativity.total_seconds
        seen: set[tuple[int, str]] = set()
        for path, behavior in self.behaviors():
            seconds = behavior.total_duration
            if math.isinf(seconds) or path in _MAY_REPEAT:
                continue  # repeating forever is a problem (or allowed) elsewhere
            phase = path.split(".")[1] if path.startswith("creativity.") else ""
            if (id(behavior), phase) in seen:  # one ``responses.every``: one warning
                continue
            seen.add((id(behavior), phase))
            if phase and seconds > 60 * self.creativity.phase(Phase.parse(phase)).minutes:
                limit = 60 * self.creativity.phase(Phase.parse(phase)).minutes
                out.append(
                    f"{path}: lasts {_duration(seconds)}, longer than its part of the story "
                    f"({_duration(limit)})"
                )
            elif seconds > story:
                out.append(
                    f"{path}: lasts {_duration(seconds)}, longer than the whole story "
                    f"({_duration(story)})"
                )
        return out


#: The profile classes, in the order of `Profile` (a character's fields of those names).
_PROFILE_CLASSES = (GeneralProfile, SocialProfile, CreativityProfile)
#: The behaviours that may repeat forever (the slots that say so).
_MAY_REPEAT = frozenset(s.path for s in played_slots() if s.repeats)


def behavior_catalogue(character: Character) -> dict[str, Behavior]:
    """Every non-empty behaviour of a character, by a stable id the page can name: a
    slot's role (``hello``, ``attention``), ``social.0`` (0-based, as the log's ``index``),
    ``climax.loops`` (a phase's answer to a shape).

    The page may only trigger behaviours by these ids, so nothing it sends is ever
    interpreted as code, a path or a new behaviour.
    """
    out: dict[str, Behavior] = {}
    for slot in played_slots():
        value = character.at(slot.path)
        if slot.kind == "behaviour":
            found = [(str(slot.role), value)]
        elif slot.kind == "behaviours":
            found = [(f"{slot.role}.{i}", b) for i, b in enumerate(value)]
        else:
            phase = slot.table.rpartition(".")[2]
            found = [(f"{phase}.{s.value}", value[s]) for s in Shape.drawable() if s in value]
        out.update((key, b) for key, b in found if not b.is_empty)
    return out


def _duration(seconds: float) -> str:
    """A length as people say it: ``40 s``, ``16.7 min``."""
    if seconds < 60:
        return f"{seconds:.3g} s"
    return f"{seconds / 60:.3g} min"


def creative_candidates(
    profile: PhaseProfile, shape: Shape
) -> tuple[Technique, list[tuple[Shape, Behavior]]]:
    """What one phase may answer to ``shape`` by its technique (the planner picks one at
    random): mirror, the shape's own response; contrast, any other shape's, and only when
    the shape has a response of its own. Empty: no creative answer. The designer's shape
    board shows exactly these; `Character.creative_answers` adds the character-wide
    rule of ``creative_share``."""
    mirrored = profile.responses.get(shape)
    if mirrored is None:
        return profile.technique, []
    if profile.technique is Technique.MIRROR:
        return Technique.MIRROR, [(shape, mirrored)]
    order = list(Shape)
    others = sorted(
        ((s, b) for s, b in profile.responses.items() if s is not shape),
        key=lambda sb: order.index(sb[0]),
    )
    return Technique.CONTRAST, others
