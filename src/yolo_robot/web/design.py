"""The character designer's engine side: a draft checked, tried, previewed and saved.

The page (``static/designer.js``) edits a draft that is a character file's data (the TOML as
JSON) and owns no rule of its own: it builds its form from `character_json_schema`
(served at ``/api/design/schema``) and sends each draft to `draft_report`, which loads
it with the character loader, as ``yolo-robot check`` does, and answers with every problem at
its field path, the photosensitivity warnings, the shape board (the planner's own rule) and
the TOML to download. Nothing here writes anywhere but the characters folder.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from yolo_robot.behaviors import Behavior
from yolo_robot.behaviors.motion import path_words
from yolo_robot.characters.loader import (
    EVERY,
    character_file_name,
    character_file_text,
    character_from_mapping,
    characters_dir,
    list_characters,
    load_character_text,
    own_characters,
)
from yolo_robot.characters.model import Character, creative_candidates
from yolo_robot.characters.serialize import behavior_data, same_character
from yolo_robot.characters.slots import page_words
from yolo_robot.checks import Invalid, page_text, parse_toml, show
from yolo_robot.color import Color, LightState
from yolo_robot.errors import CharacterError, PanelError
from yolo_robot.events import EventType, Key
from yolo_robot.vocab import Phase, Profile, Role, Shape, Technique
from yolo_robot.web.controller import MAX_UPLOAD_BYTES

__all__ = [
    "MAX_PREVIEW_MINUTES",
    "board",
    "draft_report",
    "preview",
    "save_draft",
    "split_problem",
    "start_data",
]

#: Longest story the whole-story preview plays (virtual time, but each tick still costs).
MAX_PREVIEW_MINUTES = 60.0
#: The longest touch the preview's pretend child makes (a longer minimum gets no preview).
MAX_PREVIEW_TOUCH_SECONDS = 60.0
#: The preview's light is kept at most this often (seconds): enough for a scrubber.
PREVIEW_STEP = 0.1
_PATH = re.compile(r"([A-Za-z_][\w\-]*(?:\.[\w\-]+|\[\d+\])*): (.*)", re.S)


def split_problem(problem: str) -> dict[str, str]:
    """A loader problem (``general.hello.blink.seconds: must be …``) as path and message."""
    m = _PATH.fullmatch(problem)
    if m is None:
        return {"path": "", "message": problem}
    return {"path": m.group(1), "message": m.group(2)}


def _every_path(path: str, draft: Mapping[str, Any]) -> str:
    """A path at a shape the draft answers through ``responses.every``, moved there: the
    engine sees seven responses, the form shows one field."""
    m = re.match(r"creativity\.(\w+)\.responses\.(\w+)(.*)", path, re.S)
    if m is None:
        return path
    phase, shape, rest = m.groups()
    responses = _get(draft, Profile.CREATIVITY, phase, "responses")
    if isinstance(responses, Mapping) and shape not in responses and EVERY in responses:
        return f"creativity.{phase}.responses.{EVERY}{rest}"
    return path


def _get(data: Any, *keys: str) -> Any:
    for k in keys:
        if not isinstance(data, Mapping):
            return None
        data = data.get(k)
    return data


def _toml(draft: Mapping[str, Any]) -> str:
    import tomli_w

    return tomli_w.dumps(dict(draft))


def load_draft(draft: Any) -> tuple[Character, str]:
    """The draft's character and its file text; ``CharacterError`` listing every problem.

    The text is the draft itself written as TOML (so ``responses.every`` stays as written),
    and it is loaded back: what is downloaded is what was checked."""
    if not isinstance(draft, Mapping):
        raise CharacterError("draft", [f"expected a table, got {show(draft)}"])
    character = character_from_mapping(draft, "draft")
    try:
        text = _toml(draft)
    except (TypeError, ValueError) as exc:  # a value TOML has no word for (a JSON null)
        raise CharacterError("draft", [f"cannot be written as TOML: {exc}"]) from None
    again = load_character_text(text, "draft")
    if not same_character(character, again):  # a writer bug: never offer such a file
        raise CharacterError("draft", ["the file would not load back to the same character"])
    return character, text


def draft_report(draft: Any) -> dict[str, Any]:
    """Everything the page shows about a draft: valid or not, each problem and warning at
    its field, the shape board, the file to download and its name."""
    data = draft if isinstance(draft, Mapping) else {}
    try:
        character, text = load_draft(draft)
    except CharacterError as exc:
        problems = [split_problem(p) for p in exc.problems]
        for p in problems:
            p["path"] = _every_path(p["path"], data)
        return {"valid": False, "problems": problems, "warnings": [], "notes": [], "board": None}
    warnings = [split_problem(w) for w in character.warnings()]
    for w in warnings:
        w["path"] = _every_path(w["path"], data)
    return {
        "valid": True,
        "problems": [],
        "warnings": warnings,
        "board": board(character, data),
        "notes": rule_notes(character),
        "toml": text,
        "file_name": character_file_name(character.name) + ".toml",
        "story_seconds": character.creativity.total_seconds,
    }


# -- the shape board -----------------------------------------------------------------------------
def color_words(value: Any) -> str:
    """A colour as a parent reads it: its name when it has one, else ``#rrggbb``."""
    shown = Color.parse(value).hex()
    return str(page_words()["colour"].get(shown, shown))


def summary(b: Behavior) -> str:
    """A behaviour in a few plain words: ``red instant light + circle move``."""
    words = []
    for part in behavior_data(b):
        if part["part"] == "blink":
            words.append(f"{color_words(part['color'])} {part['kind'].replace('_', ' ')} light")
        elif part["part"] == "move":
            words.append(f"{path_words(str(part['shape']))} move")
        else:
            words.append(str(part["part"]))
    return " + ".join(words) or "nothing"


def _note(technique: Technique, shape: Shape, candidates: list[Any], has_own: bool) -> str:
    if candidates:
        return ""
    if technique is Technique.CONTRAST and has_own:
        return "a surprise needs an answer for another shape too: none is set"
    return f"no answer for {shape.a_word}: nothing creative happens"


def board(character: Character, draft: Mapping[str, Any] | None = None) -> list[dict[str, Any]]:
    """The seven shapes × three phases: what the planner may answer in each (its own rule,
    ``characters.model.creative_candidates``), with the field each answer is edited in."""
    data = draft or {}
    out = []
    for phase in Phase.story():
        profile = character.creativity.phase(phase)
        row = []
        for shape in Shape.drawable():
            technique, candidates = creative_candidates(profile, shape)
            answers = [
                {
                    "shape": s.value,
                    "summary": summary(b),
                    "path": _every_path(f"creativity.{phase.value}.responses.{s.value}", data),
                }
                for s, b in candidates
            ]
            row.append(
                {
                    "shape": shape.value,
                    "technique": technique.value,
                    "answers": answers,
                    "empty": not answers,
                    "note": _note(technique, shape, answers, shape in profile.responses),
                }
            )
        out.append(
            {
                "phase": phase.value,
                "minutes": profile.minutes,
                "technique": profile.technique.value,
                "social_share": social_share(character),
                "cells": row,
            }
        )
    return out


def social_share(character: Character) -> float:
    """The share of answers to a touch that are social rather than creative (when both
    could answer): none without social behaviours; else 1 − the character's
    ``creative_share``."""
    if not character.social.behaviors:
        return 0.0
    return round(1.0 - character.creativity.creative_share, 6)


def rule_notes(character: Character) -> list[dict[str, str]]:
    """The planner's rules where they bite, beside the field they come from: a phase whose
    shapes mostly get no creative answer, a contrast phase that cannot surprise."""
    notes = []
    for phase in Phase.story():
        profile = character.creativity.phase(phase)
        answered = [s for s in Shape.drawable() if creative_candidates(profile, s)[1]]
        path = f"creativity.{phase.value}"
        if profile.technique is Technique.CONTRAST and len(profile.responses) == 1:
            notes.append(
                {
                    "path": f"{path}.technique",
                    "message": "a surprise (contrast) answers a shape with another shape's "
                    "answer: with answers for only one shape, nothing can answer",
                }
            )
        elif profile.minutes > 0 and len(answered) < len(Shape.drawable()):
            missing = len(Shape.drawable()) - len(answered)
            social = "; a friendly answer may come instead" if character.social.behaviors else ""
            notes.append(
                {
                    "path": f"{path}.responses",
                    "message": f"{missing} of {len(Shape.drawable())} shapes get no creative "
                    f"answer here (see the shape board){social}",
                }
            )
    return notes


# -- the whole story in virtual time -------------------------------------------------------
def _preview_script(character: Character) -> Any:
    """A pretend child: a first touch (the hello), then in each phase one touch per shape
    in turn over its first 60 %, so that the rest may bring the attention call."""
    from yolo_robot.scenario import Scenario, ScenarioAction

    hold = max(2.5, character.general.minimum_touch_seconds + 1.0)
    actions: list[ScenarioAction] = []

    def touch(at: float, shape: Shape) -> None:
        actions.append(ScenarioAction(at, "hold"))
        actions.append(ScenarioAction(at + 0.2, "drag", shape=shape, seconds=hold - 0.4))
        actions.append(ScenarioAction(at + hold, "release"))

    touch(1.0, Shape.STRAIGHT)
    story_start = 1.0 + hold  # the story starts at the first release
    shapes = list(Shape.drawable())
    k = 0
    for phase in Phase.story():
        start = story_start + character.creativity.phase_start(phase)
        length = 60.0 * character.creativity.phase(phase).minutes
        # the hello plays first: the first answers come after it
        begin = start + (
            character.general.hello.total_duration if phase is Phase.RISING_ACTION else 0
        )
        gap = max(hold + 6.0, 0.6 * length / len(shapes))
        t = begin + 2.0
        while t + hold < start + 0.6 * length:
            touch(t, shapes[k % len(shapes)])
            k += 1
            t += gap
    return Scenario(tuple(actions), name="designer preview")


def preview(character: Character, seed: int = 0) -> dict[str, Any]:
    """The character's whole story played by the real engine in virtual time: what ran when
    (and why), the light as it changed, the phases and the pretend touches."""
    from yolo_robot.clock import VirtualClock
    from yolo_robot.launch import ScriptedShapes, SessionSpec, build_session, sim_body
    from yolo_robot.planner import Decision
    from yolo_robot.session import Session

    if character.creativity.total_seconds > 60 * MAX_PREVIEW_MINUTES:
        raise PanelError(
            f"the preview plays stories of up to {MAX_PREVIEW_MINUTES:g} minutes; this one "
            f"lasts {character.creativity.total_seconds / 60:g}"
        )
    if character.general.minimum_touch_seconds > MAX_PREVIEW_TOUCH_SECONDS:
        raise PanelError(
            f"the preview's pretend child touches for at most {MAX_PREVIEW_TOUCH_SECONDS:g} s; "
            f"this character answers only touches of {character.general.minimum_touch_seconds:g} s"
        )
    script = _preview_script(character)
    body = sim_body(script, seed)
    world = body.world
    drags = [(a.at, a.shape) for a in script.actions if a.shape is not None]
    lights: list[list[Any]] = []
    last: list[Any] = ["", -1.0]

    def on_tick(session: Session, decision: Decision) -> None:
        """The light when it changed, at most every PREVIEW_STEP (a fade is many changes)."""
        shown = _hex(decision.light)
        if shown != last[0] and session.now - last[1] >= PREVIEW_STEP - 1e-9:
            last[0], last[1] = shown, session.now
            lights.append([round(session.now, 3), shown])

    session = build_session(
        SessionSpec(
            character,
            body=body,
            scenario=script,
            clock=VirtualClock(),
            recognizer=ScriptedShapes(drags, lambda: world.now),
            seed=seed,
            metadata={"app": "designer-preview"},
            tick_listeners=(on_tick,),
        )
    )
    result = session.run()
    records = session.log.records
    behaviors: list[dict[str, Any]] = []
    open_runs: dict[Any, dict[str, Any]] = {}
    for r in records:
        if r.get("type") == EventType.BEHAVIOR_START:
            run = {
                "t": r.get("t"),
                "end": None,
                "role": r.get("role"),
                "name": r.get("name"),
                "info": {
                    k: r[k]
                    for k in (
                        Key.TECHNIQUE,
                        Key.SHAPE,
                        Key.ANSWERED_WITH,
                        Key.PHASE,
                        Key.TRIGGER,
                        Key.INDEX,
                    )
                    if k in r
                },
            }
            run["words"] = run_words(character, run)
            open_runs[r.get("id")] = run
            behaviors.append(run)
        elif r.get("type") == EventType.BEHAVIOR_END:
            run_end = open_runs.pop(r.get("id"), None)
            if run_end is not None:
                run_end["end"] = r.get("t")
    phases = [
        {"t": r.get("t"), "phase": r.get("phase")}
        for r in records
        if r.get("type") == EventType.PHASE
    ]
    touches = [{"t": a.at, "shape": a.shape.value} for a in script.actions if a.shape is not None]
    return {
        "seconds": round(result.seconds, 3),
        "end_reason": result.reason,
        "lights": lights,
        "behaviours": behaviors,
        "phases": phases,
        "touches": touches,
    }


#: Why each kind of behaviour plays, as the preview says it (a creative answer says more).
_ROLE_WORDS: dict[str, str] = {
    Role.HELLO: "Saying hello",
    Role.GOODBYE: "Saying goodbye",
    Role.PUPPETEER: "Being held",
    Role.IDLE: "Waiting quietly",
    Role.ATTENTION: "Calling for attention",
    Role.SOCIAL: "A friendly answer to your touch",
}


def _played(character: Character, run: Mapping[str, Any]) -> Behavior | None:
    """The character's behaviour a run of the preview played (from its log record)."""
    role, info = run.get("role"), run.get("info", {})
    try:
        if role in (Role.HELLO, Role.GOODBYE, Role.PUPPETEER, Role.IDLE):
            return getattr(character.general, str(role))  # type: ignore[no-any-return]
        if role == Role.ATTENTION:
            return character.social.attention
        if role == Role.SOCIAL:
            return character.social.behaviors[int(info["index"])]
        if role == Role.CREATIVITY:
            profile = character.creativity.phase(Phase.parse(info["phase"]))
            return profile.responses[Shape.parse(info["answered_with"])]
    except (KeyError, IndexError, ValueError, TypeError):
        return None
    return None


def run_words(character: Character, run: Mapping[str, Any]) -> str:
    """What a run of the preview plays and why, in a parent's words: the behaviour's own
    light and move (``Answering your zig-zag: red instant light (copying your shape)``)."""
    played = _played(character, run)
    what = summary(played) if played is not None else str(run.get("name", ""))
    info = run.get("info", {})
    if run.get("role") != Role.CREATIVITY:
        return f"{_ROLE_WORDS.get(str(run.get('role')), str(run.get('role')))}: {what}"
    try:
        drawn = Shape.parse(info.get("shape")).word
        answer = Shape.parse(info.get("answered_with"))
    except ValueError:
        return f"Answering your shape: {what}"
    why = (
        "copying your shape"
        if info.get("technique") != Technique.CONTRAST.value
        else f"a surprise: the answer to {answer.a_word}"
    )
    return f"Answering your {drawn}: {what} ({why})"


def _hex(light: LightState) -> str:
    shown = light.as_json()["emitted"]
    return str(shown)


# -- starting points and saving ------------------------------------------------------------
def start_data(name: str) -> dict[str, Any]:
    """A shipped character's (or the folder's) file data, as the designer starts from it:
    the file as written, so ``responses.every`` stays one field."""
    listed = character_file_text(name) if name in list_characters() else None
    if listed is None:
        raise PanelError(f"no character named {show(name)}")
    try:
        return dict(parse_toml(listed[0]))
    except Invalid as exc:
        raise PanelError(f"{name}: {exc}") from None


def open_text(text: str) -> dict[str, Any]:
    """A file the user opened, as a draft (problems are the check's to report)."""
    try:
        data = parse_toml(page_text(text))
    except Invalid as exc:
        raise PanelError(f"this is not a character file: {exc}") from None
    return dict(data)


def save_draft(draft: Any, folder: Path | None = None) -> Path:
    """Save a valid draft into the characters folder as ``NAME.toml`` (atomically), where
    ``run --character NAME`` and the panel's list find it; ``PanelError`` if it cannot be."""
    folder = characters_dir() if folder is None else folder
    if folder is None:
        raise PanelError(
            "this panel has no characters folder (YOLO_ROBOT_CHARACTERS_DIR): download "
            "the file instead"
        )
    try:
        character, text = load_draft(draft)
    except CharacterError as exc:
        raise PanelError(f"not saved: {len(exc.problems)} problem(s) to fix first") from None
    if len(text.encode("utf-8")) > MAX_UPLOAD_BYTES:
        raise PanelError(f"not saved: the file would be larger than {MAX_UPLOAD_BYTES // 1024} KiB")
    stem = character_file_name(character.name)
    if stem in list_characters() and stem not in own_characters(folder):
        raise PanelError(f"{stem!r} is a shipped character: give yours another name")
    target = folder / f"{stem}.toml"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{stem}.", suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except OSError as exc:
        raise PanelError(
            f"cannot save into {folder}: {exc.strerror or exc}; download the file instead"
        ) from None
    return target
