"""Research commands: ``export``, ``report``, ``replay``, ``participants``.

The study options of the session commands (``--participant --condition --experimenter
--study-mode``) are declared with the other shared options, in `yolo_robot.apps.options`.

Everything heavy (pympi-ling, matplotlib) is imported inside the command functions, so
registering these commands costs nothing at start-up.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from yolo_robot.apps.options import PANEL
from yolo_robot.checks import (
    cli_number,
    cli_output_folder,
    cli_replay_speed,
    cli_video_seconds,
)

_TARGETS = ("elan", "boris", "boris-project", "csv", "bids")


def register(sub: Any) -> None:
    e = sub.add_parser(
        "export",
        help="export session logs for ELAN, BORIS, R/pandas (CSV) or BIDS",
        description="Convert session logs into annotation files a coder or analyst opens.",
    )
    e.add_argument("logs", nargs="+", metavar="LOG", help="session log(s) (.jsonl)")
    e.add_argument(
        "--to",
        required=True,
        choices=_TARGETS,
        help="the format to write (boris and boris-project: a BORIS project file; bids: a "
        "BIDS dataset folder)",
    )
    e.add_argument(
        "--out",
        default=None,
        help="folder for the files (default: beside the log, or beside the video with "
        "--video; bids: the dataset folder, default bids/ beside the first log; csv "
        "--combined: a .csv file or a folder for sessions.csv)",
    )
    e.add_argument(
        "--combined",
        action="store_true",
        help="csv: one long table of every log given, instead of one file per log",
    )
    e.add_argument(
        "--video",
        default=None,
        help="the session's video, linked from the ELAN file and named in BORIS",
    )
    e.add_argument(
        "--offset",
        type=cli_number(-1e7, 1e7),
        default=0.0,
        help="video time (s) at session time 0 (default 0)",
    )
    e.add_argument(
        "--sync-marks",
        type=cli_video_seconds,
        nargs=2,
        default=None,
        metavar=("START", "END"),
        help="video times (s) of the first flash of the start and end sync "
        "patterns: sets offset and drift (overrides --offset)",
    )
    e.add_argument("--force", action="store_true", help="replace existing output files")
    e.set_defaults(func=cmd_export)

    sh = sub.add_parser(
        "share",
        help="a de-identified copy of session logs and their exports, fit to share",
        description="Copy session logs without calendar dates or clock times (times from "
        "each session's start, a participant's sessions in order), experimenter codes "
        "mapped, free text dropped; with a combined CSV, a BIDS dataset and SHARING.md "
        "saying what changed. The originals are only read.",
    )
    sh.add_argument("logs", nargs="+", metavar="LOG", help="session log(s) (.jsonl)")
    sh.add_argument("--out", required=True, help="folder for the copy (new or empty)")
    sh.add_argument("--force", action="store_true", help="write into a folder not empty")
    sh.set_defaults(func=cmd_share)

    ag = sub.add_parser(
        "agreement",
        help="agreement between two coders (ELAN or BORIS): Cohen's kappa, percent",
        description="Cohen's kappa on time slices and percent agreement per tier and per "
        "code between two coders' ELAN files (.eaf) or BORIS tabular exports (.tsv/.csv); "
        "with --log, each coder against the robot's own log too.",
    )
    ag.add_argument("coder_a", metavar="CODER_A", help="the first coder's .eaf, .tsv or .csv")
    ag.add_argument("coder_b", metavar="CODER_B", help="the second coder's file")
    ag.add_argument(
        "--tier",
        action="append",
        default=[],
        help="compare this tier (ELAN) or subject (BORIS) only; repeatable (default: all "
        "both coded)",
    )
    ag.add_argument(
        "--slice",
        type=cli_number(0.001, 60),
        default=0.5,
        help="the time slice in seconds (default 0.5)",
    )
    ag.add_argument("--log", default=None, help="the session's log: each coder against it")
    ag.add_argument(
        "--offset",
        type=cli_number(-1e7, 1e7),
        default=0.0,
        help="with --log: video time (s) at session time 0, for a coder file that does not "
        "record it (an ELAN export records its --offset or --sync-marks and that is used)",
    )
    ag.set_defaults(func=cmd_agreement)

    r = sub.add_parser(
        "report",
        help="an offline HTML report of session logs (timelines and figures)",
        description="Write report.html (no network needed to view it) with a timeline and "
        "the usual figures per session, and the same figures by condition.",
    )
    r.add_argument("logs", nargs="+", metavar="LOG", help="session log(s) (.jsonl)")
    r.add_argument(
        "--out",
        default="report",
        type=lambda raw: str(cli_output_folder(raw)),
        help="output folder (default: ./report)",
    )
    r.set_defaults(func=cmd_report)

    p = sub.add_parser(
        "replay",
        help="replay a recorded session in time: printed, or in the web panel (--panel)",
        description="Play a session log back at its own pace (or --speed times faster): "
        "its events printed as they happened, or shown read-only in the web panel.",
        parents=[PANEL],
    )
    p.add_argument("log", metavar="LOG", help="a session log (.jsonl)")
    p.add_argument(
        "--speed",
        type=cli_replay_speed,
        default=1.0,
        help="times faster than real (default 1)",
    )
    p.add_argument("--fast", action="store_true", help="no waiting: print everything at once")
    p.add_argument(
        "--rerun",
        action="store_true",
        help="re-run the session from its log (character, seed, model; the scenario, or the "
        "child's logged touches and movement) and check it gives the same events (exit 1 "
        "if not)",
    )
    p.add_argument(
        "--shapes-model",
        default=None,
        help="with --rerun: the shape model file the session used (found by its hash)",
    )
    p.add_argument(
        "--panel",
        action="store_true",
        help="show it in the web panel (read-only: lights, behaviour, phase, shape, events)",
    )
    p.set_defaults(func=cmd_replay)

    q = sub.add_parser("participants", help="list or delete participants' session logs")
    qsub = q.add_subparsers(dest="participants_command", metavar="ACTION", required=True)
    ql = qsub.add_parser("list", help="participants with logs, and how many sessions each")
    ql.add_argument("--logs", default="logs", help="the log folder (default: ./logs)")
    ql.set_defaults(func=cmd_participants_list)
    qd = qsub.add_parser("delete", help="delete every session log of one participant")
    qd.add_argument("participant", help="the participant id (e.g. P07)")
    qd.add_argument("--logs", default="logs", help="the log folder (default: ./logs)")
    qd.add_argument(
        "--also",
        action="append",
        default=[],
        metavar="DIR",
        help="also search this folder for the participant's exports (ELAN files beside "
        "videos, reports); repeatable",
    )
    qd.add_argument("--yes", action="store_true", help="delete without asking")
    qd.add_argument(
        "--dry-run",
        action="store_true",
        help="list what would be deleted or rewritten, and why, and delete nothing",
    )
    qd.set_defaults(func=cmd_participants_delete)


# -- commands ---------------------------------------------------------------------------
def cmd_export(args: argparse.Namespace) -> int:
    from yolo_robot.checks import output_file_problem, output_folder_problem
    from yolo_robot.errors import ExportError
    from yolo_robot.research.exports import export_logs

    # Said before any log is read or any file written.
    if args.out:
        to_file = args.to == "csv" and args.combined and args.out.endswith(".csv")
        why = (output_file_problem if to_file else output_folder_problem)(Path(args.out))
        if why is not None:
            raise ExportError(f"--out {args.out}: {why}")
    if args.video and Path(args.video).is_dir():
        raise ExportError(f"--video {args.video}: is a folder: give the video file")

    written = export_logs(
        [Path(p) for p in args.logs],
        args.to,
        out=Path(args.out) if args.out else None,
        video=Path(args.video) if args.video else None,
        offset=args.offset,
        sync_marks=tuple(args.sync_marks) if args.sync_marks else None,
        force=args.force,
        combined=args.combined,
    )
    for path in written:
        print(path)
    return 0


def _say_skipped(exc: Exception) -> None:
    """A log left out by a command that works on the rest: said with the reason."""
    print(f"yolo-robot: warning: skipped {exc}", file=sys.stderr)


def cmd_agreement(args: argparse.Namespace) -> int:
    from yolo_robot.research.agreement import (
        agreement,
        format_agreement,
        in_session_time,
        log_annotations,
        read_annotations,
        read_sync,
    )
    from yolo_robot.research.model import VideoSync, load_session

    a, b = Path(args.coder_a), Path(args.coder_b)
    coded = {a.name: read_annotations(a), b.name: read_annotations(b)}
    pairs = [(a.name, b.name)]
    in_session = {}  # each coder's video time back to the log's (the file's own mapping)
    if args.log:
        coded["log"] = log_annotations(load_session(Path(args.log)))
        for p in (a, b):
            in_session[p.name] = in_session_time(
                coded[p.name], read_sync(p) or VideoSync(args.offset)
            )
        pairs += [(a.name, "log"), (b.name, "log")]
    for i, (x, y) in enumerate(pairs):
        if i:
            print()
        if y == "log":  # only the tiers whose codes are the log's events
            mine = {t.tier for t in coded[x]} & {t.tier for t in coded["log"]}
            tiers = [t for t in (args.tier or sorted(mine)) if t in mine]
            if not tiers:
                print(f"{x} vs log: no tier of {x} is one of the log's")
                continue
        else:
            tiers = args.tier
        xs = in_session[x] if y == "log" else coded[x]
        result = agreement(xs, coded[y], names=(x, y), slice_seconds=args.slice, tiers=tiers)
        for line in format_agreement(result):
            print(line)
    return 0


def cmd_share(args: argparse.Namespace) -> int:
    from yolo_robot.research.share import share_study

    result = share_study([Path(p) for p in args.logs], Path(args.out), force=args.force)
    print(
        f"{len(result.logs)} log(s) and {len(result.exports)} export file(s) de-identified "
        f"in {result.folder} (read {result.folder / 'SHARING.md'})"
    )
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from yolo_robot.log import restrict_folder, restrict_written
    from yolo_robot.research.participants import MANIFEST_SUFFIX
    from yolo_robot.research.report import write_report

    out, logs = Path(args.out), [Path(p) for p in args.logs]
    new = not out.exists()
    path = write_report(logs, out, skipped=_say_skipped)
    # the children's data as in the logs: the logs' mode (and the manifests beside them)
    restrict_written(
        [path, out / "figures.json", *(p.with_name(p.stem + MANIFEST_SUFFIX) for p in logs)]
    )
    if new:
        restrict_folder(out)
    print(f"report written to {path}")
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from yolo_robot.log import format_event, read_log
    from yolo_robot.research.replay import replay

    if args.rerun:
        return _rerun(args)
    if args.panel:
        from yolo_robot.web import server
        from yolo_robot.web.replay import ReplayController

        controller = ReplayController(read_log(Path(args.log)), speed=args.speed)
        controller.start()
        return server.serve_panel(
            controller,
            host=args.host,
            port=args.port,
            open_browser=not args.no_browser,
            title="YOLO replay",
        )

    replay(
        Path(args.log),
        lambda r: print(format_event(r), flush=True),
        speed=args.speed,
        fast=args.fast,
    )
    return 0


def _rerun(args: argparse.Namespace) -> int:
    from yolo_robot.research.rerun import rerun_log

    path = Path(args.log)
    model = Path(args.shapes_model) if args.shapes_model else None
    result = rerun_log(path, shapes_model=model)
    header = result.records[0] if result.records else {}
    child = (
        f"scenario {header.get('scenario')}"
        if header.get("scenario_toml")
        else "the child replayed from the log"
    )
    print(
        f"re-ran {header.get('character')} (sha256 {str(header.get('character_sha256'))[:12]}…) "
        f"with {child}, seed {header.get('seed')}: {len(result.records)} events"
    )
    for note in result.notes:
        print(f"note: {note}")
    if result.same:
        print(f"same {result.compared} events as {path} (wall-clock times aside)")
        return 0
    for d in result.differences:
        print(f"differs: {d}")
    return 1


def cmd_participants_list(args: argparse.Namespace) -> int:
    from yolo_robot.research.participants import find_sessions_by_participant

    found = find_sessions_by_participant(Path(args.logs), _say_skipped)
    for pid, paths in sorted(found.items()):
        print(f"{pid or '(none)':12s}  {len(paths)} session(s)")
    return 0


def _confirm(prompt: str) -> bool:
    """A y/N question; the end of input (Ctrl-D, a closed pipe) answers no."""
    try:
        answer = input(prompt)
    except EOFError:
        print()
        return False
    return answer.strip().lower() in ("y", "yes")


def cmd_participants_delete(args: argparse.Namespace) -> int:
    from yolo_robot.research.participants import carry_out, leftovers, plan_deletion

    logs, pid = Path(args.logs), args.participant
    also = [Path(d) for d in args.also]

    def warn(text: str) -> None:
        print(f"yolo-robot: warning: {text}", file=sys.stderr)

    for d in also:
        if not d.is_dir():
            warn(f"--also {d} is not a folder; not searched")
    plan = plan_deletion(logs, pid, also)
    searched = ", ".join(str(d) for d in [logs, *also])
    for item in plan.skipped:
        warn(f"skipped {item.path}: {item.why}")
    for item in plan.kept:
        warn(f"keeping {item.path}: {item.why}")
    if not plan.delete and not plan.rewrite:
        print(f"no files of participant {pid} under {searched}")
        return 0
    verb = "would " if args.dry_run else ""
    for item in plan.delete:
        print(f"  {verb}delete   {item.path}  ({item.why})")
    for item in plan.rewrite:
        print(f"  {verb}rewrite  {item.path}  ({item.why})")
    if args.dry_run:
        print(
            f"dry run: nothing deleted ({len(plan.delete)} file(s) would be, "
            f"{len(plan.rewrite)} rewritten)"
        )
        return 0
    question = f"delete these {len(plan.delete)} file(s)"
    if plan.rewrite:
        question += f" and rewrite {len(plan.rewrite)}"
    if not args.yes and not _confirm(f"{question}? [y/N] "):
        print("yolo-robot: nothing deleted", file=sys.stderr)
        return 1
    result = carry_out(plan, logs, also)
    deleted = result.deleted
    print(f"deleted {len(deleted)} file(s) of participant {pid}", file=sys.stderr)
    for path in result.rewritten:
        print(f"rewrote {path} without participant {pid}", file=sys.stderr)
    for path, why in result.failed:
        warn(f"could not delete {path}: {why}")
    for path in result.remaining:
        warn(f"{path} is still a log of {pid} (found again after deleting): delete it by hand")
    for item in plan.shared:
        warn(f"{item.path} ({item.why}) holds {pid}'s data with other sessions: regenerate it")
    for item in plan.unreachable:
        warn(
            f"{item.path} ({item.why}) was made from {pid}'s session but cannot be reached "
            "(moved, renamed, or on a drive not mounted): delete it by hand"
        )
    reported = {i.path.parent for i in plan.shared}  # report folders
    done = [*deleted, *result.rewritten, *(i.path for i in plan.kept)]
    ids = plan.session_ids
    for path in leftovers([logs, *also], pid, ids, skip=done):
        if path.resolve().parent not in reported:
            warn(f"{path} still mentions {pid} or one of its sessions: edit or regenerate it")
    warn(
        f"only {searched} were searched: videos, copies and exports written elsewhere "
        f"(--out, beside videos; other computers) are yours to delete. Search them for "
        f"{pid} and the session ids {', '.join(ids) or '(none)'} (or pass --also DIR)"
    )
    if not result.complete:
        print(
            f"yolo-robot: error: {len(result.failed) + len(result.remaining)} file(s) of "
            f"participant {pid} could not be deleted (listed above)",
            file=sys.stderr,
        )
        return 1
    return 0
