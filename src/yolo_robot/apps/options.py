"""The options that several commands share, declared once as argparse parent parsers.

A command takes the groups it needs (``parents=[CHARACTER, SESSION, STUDY]``), and reads
them back as typed values: `session_options` gives a `SessionOptions`
(character, seed, rate, recognition, log, study metadata, fsync) that becomes a
`SessionSpec` with `SessionOptions.spec`. No command
edits another's parser or sees another's arguments: ``simulate``, ``run`` and ``sim`` say
which groups they take, and that is all.

Nothing heavy is imported here: building the parser is what ``yolo-robot --help`` does.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from yolo_robot import DEFAULT_CHARACTER
from yolo_robot.checks import (
    cli_integer,
    cli_output_file,
    cli_output_folder,
    cli_rate,
    cli_seed,
)
from yolo_robot.vocab import RecognitionMode

if TYPE_CHECKING:
    from yolo_robot.characters import Character
    from yolo_robot.launch import SessionSpec
    from yolo_robot.research.study import StudyInfo

__all__ = [
    "CHARACTER",
    "DEFAULT_CHARACTER",
    "DEFAULT_PORT",
    "ONE_SESSION",
    "PANEL",
    "SESSION",
    "SHAPES",
    "STUDY",
    "SessionOptions",
    "recognizer_for",
    "session_options",
    "study_info",
]

DEFAULT_PORT = 8765


def _parent() -> argparse.ArgumentParser:
    return argparse.ArgumentParser(add_help=False)


#: ``--character``: a shipped character or a file.
CHARACTER = _parent()
CHARACTER.add_argument(
    "--character",
    "-c",
    default=DEFAULT_CHARACTER,
    help=f"a shipped character name or a .toml file (default: {DEFAULT_CHARACTER})",
)

#: What every session command takes: seed, control rate, the log folder.
SESSION = _parent()
SESSION.add_argument(
    "--seed", type=cli_seed, default=None, help="random seed (default: random, logged)"
)
SESSION.add_argument("--rate", type=cli_rate, default=50.0, help="control rate in Hz (default 50)")
SESSION.add_argument(
    "--recognition",
    choices=[m.value for m in RecognitionMode],
    default=None,
    help="what the answer after a release recognises: gesture (the whole touch) or windows "
    "(the original's 3 s windows); default: the character's general.recognition",
)
SESSION.add_argument(
    "--log-dir",
    default=None,
    type=lambda raw: str(cli_output_folder(raw)),
    help="write each session's log into this folder (in study mode: DIR/<participant>/)",
)

#: What a command that runs one session in the terminal adds: its log file, and quiet.
ONE_SESSION = _parent()
ONE_SESSION.add_argument(
    "--log",
    default=None,
    type=lambda raw: str(cli_output_file(raw)),
    help="write the JSON Lines session log to this file (taken: a free name beside it)",
)
ONE_SESSION.add_argument("--quiet", "-q", action="store_true", help="print only the summary")
ONE_SESSION.add_argument(
    "--verbose",
    "-v",
    action="store_true",
    help="print every event with all its fields (the log's words), not one plain line",
)

#: ``--shapes-model``: another shape model than the body's own.
SHAPES = _parent()
SHAPES.add_argument(
    "--shapes-model",
    default=None,
    metavar="robot|gesture|FILE",
    help="the shape model: robot (trained on real robot traces), gesture (on synthetic "
    "ones), or a file made by 'shapes train' (default: the body's own: robot on the "
    "robot, gesture in the simulator and the panel)",
)


def recognizer_for(body_model: str, args: Any, config: Any = None) -> Any:
    """The shape model to play with: ``--shapes-model``, else the robot config's
    ``[shapes] model``, else the body's own (``Body.shapes_model``)."""
    from yolo_robot.shapes import load_recognizer

    chosen = getattr(args, "shapes_model", None)
    if not chosen and config is not None:
        chosen = config.shapes.model
    return load_recognizer(chosen or body_model)


#: The study metadata of research sessions (codes, never names).
STUDY = _parent()
_study = STUDY.add_argument_group("study", "metadata for research sessions (codes, never names)")
_study.add_argument("--participant", default=None, help="pseudonymous participant id, e.g. P07")
_study.add_argument("--condition", default=None, help="study condition, e.g. contrast-first")
_study.add_argument("--experimenter", default=None, help="experimenter code, e.g. E2")
_study.add_argument(
    "--study-mode",
    action="store_true",
    help="a study session: participant and guardian consent required, sync flashes on, "
    "log under logs/<participant>/",
)
_study.add_argument(
    "--study",
    default=None,
    metavar="FILE",
    help="a study file (TOML): name, authors, licence, ethics approval, participant-code "
    "pattern, and each participant's consent date, assent and age (docs/study.md)",
)
_study.add_argument(
    "--consent-date",
    default=None,
    metavar="YYYY-MM-DD",
    help="the day a parent or guardian gave informed consent (required in study mode)",
)
_study.add_argument("--assent", default=None, help="did the child assent: yes, no or not-asked")
_study.add_argument("--age", default=None, help="the child's age in years (7) or a band (6-8)")


def _on_off(group: Any, name: str, on: str, off: str) -> None:
    """``--name`` / ``--no-name``; neither given leaves None (the study mode decides)."""
    group.add_argument(f"--{name}", dest=name, action="store_true", default=None, help=on)
    group.add_argument(f"--no-{name}", dest=name, action="store_false", help=off)


_on_off(
    _study,
    "sync",
    "flash the video-sync pattern at start and end",
    "no sync flashes, even in study mode",
)
_on_off(
    _study,
    "fsync",
    "fsync the log after every event (survives power loss; default in study mode)",
    "flush only, even in study mode",
)

#: Where a web panel is served (``sim``, ``run --panel``, ``replay --panel``).
PANEL = _parent()
PANEL.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1)")
PANEL.add_argument(
    "--port",
    type=cli_integer(0, 65535),
    default=DEFAULT_PORT,
    help=f"port (default {DEFAULT_PORT}; 0 = any)",
)
PANEL.add_argument("--no-browser", action="store_true", help="do not open a web browser")


def study_info(args: argparse.Namespace) -> StudyInfo:
    """The parsed study options, checked (a participant code that may be a name is
    refused). Options a command does not take count as not given.

    Args:
        args: the command line, parsed by a parser built on these parents.
    """
    from yolo_robot.research.study import StudyInfo, load_study_file

    participant = getattr(args, "participant", None)
    study_file = getattr(args, "study", None)
    fields = load_study_file(study_file, participant) if study_file else {}
    given = {
        "participant_id": participant,
        "condition": getattr(args, "condition", None),
        "experimenter": getattr(args, "experimenter", None),
        "consent_date": getattr(args, "consent_date", None),
        "assent": getattr(args, "assent", None),
        "age": getattr(args, "age", None),
    }
    fields.update({k: v for k, v in given.items() if v is not None})  # the command wins
    return StudyInfo(
        **fields,
        study_mode=bool(getattr(args, "study_mode", False)),
        sync=getattr(args, "sync", None),
    )


@dataclass(frozen=True)
class SessionOptions:
    """The shared session options of one command line, parsed and checked.

    Args:
        character: the character's name or file (``--character``).
        seed: ``--seed``; None: a random one, logged.
        rate: control-loop ticks per second (``--rate``).
        recognition: ``--recognition``; None: the character's ``general.recognition``.
        log: the log file (``--log``).
        log_dir: the folder of dated log files (``--log-dir``).
        quiet: print no event lines (``--quiet``).
        verbose: print every event's fields rather than its plain line.
        study: the study options (participant, condition, ...), checked.
        fsync: fsync the log after every event; None: in study mode only.
        header: ``command`` and ``options`` for the session header: the call as typed, every option.
    """

    character: str = DEFAULT_CHARACTER
    seed: int | None = None
    rate: float = 50.0
    recognition: RecognitionMode | None = None
    log: str | None = None
    log_dir: str | None = None
    quiet: bool = False
    verbose: bool = False
    study: StudyInfo | None = None
    fsync: bool | None = None
    header: Mapping[str, Any] = field(default_factory=dict)

    def spec(self, character: Character, **more: Any) -> SessionSpec:
        """These options as a session of ``character``; ``more`` sets the other fields
        (body, clock, scenario, metadata, listeners...).

        Args:
            character: the character, loaded.
            more: the other fields of `SessionSpec` (body, clock, scenario, metadata, listeners...);
                ``metadata`` adds to the header.
        """
        from yolo_robot.launch import SessionSpec

        metadata = {**self.header, **more.pop("metadata", {})}
        return SessionSpec(
            character,
            seed=self.seed,
            rate=self.rate,
            recognition=self.recognition,
            log=self.log,
            log_dir=self.log_dir,
            study=self.study,
            fsync=self.fsync,
            metadata=metadata,
            **more,
        )


def session_options(args: argparse.Namespace) -> SessionOptions:
    """The `CHARACTER`, `SESSION` and `STUDY` options of ``args``.

    Args:
        args: the command line, parsed by a parser built on these parents.
    """
    from yolo_robot.provenance import command_setup

    study = study_info(args)
    mode = getattr(args, "recognition", None)
    return SessionOptions(
        character=str(getattr(args, "character", None) or DEFAULT_CHARACTER),
        seed=getattr(args, "seed", None),
        rate=float(getattr(args, "rate", 50.0)),
        recognition=None if mode is None else RecognitionMode.parse(mode),
        log=getattr(args, "log", None),
        log_dir=getattr(args, "log_dir", None),
        quiet=bool(getattr(args, "quiet", False)),
        verbose=bool(getattr(args, "verbose", False)),
        study=study,
        fsync=getattr(args, "fsync", None),
        header=command_setup(
            getattr(args, "argv", None), vars(args), study_mode=bool(study and study.study_mode)
        ),
    )
