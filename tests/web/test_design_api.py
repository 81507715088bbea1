"""The character designer's API, in-process: schema, checks, try, use, save, preview."""

from __future__ import annotations

import dataclasses
import itertools
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from starlette.testclient import TestClient

from tests.web.test_web_api import connect
from tests.web.web_support import BASE, REPO
from yolo_robot.behaviors.light import LIGHT_KINDS
from yolo_robot.behaviors.schema import BEHAVIOR_KINDS
from yolo_robot.characters import find_character, list_characters, load_character
from yolo_robot.characters import model as character_model
from yolo_robot.characters.loader import CHARACTERS_DIR_ENV
from yolo_robot.characters.serialize import same_character
from yolo_robot.characters.slots import character_json_schema, slots
from yolo_robot.checks import MAX_STORY_SECONDS
from yolo_robot.clock import ManualTime
from yolo_robot.errors import CharacterError, PanelError
from yolo_robot.vocab import Phase
from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController
from yolo_robot.web.design import draft_report, load_draft, preview

RED_SPIKES: dict[str, Any] = {
    "name": "Red Fox",
    "creativity": {
        "rising_action": {
            "minutes": 1.0,
            "technique": "mirror",
            "responses": {
                "spikes": {
                    "blink": {
                        "kind": "instant",
                        "color": "#ff0000",
                        "brightness": "high",
                        "repetitions": 2,
                        "seconds": 1.0,
                    }
                },
                "circle": {"move": {"shape": "circle", "speed": 50, "seconds": 2.0}},
            },
        }
    },
}


def _flashing(per_second: float, brightness: str = "high", reps: int = 10) -> dict[str, Any]:
    blink = {
        "kind": "instant",
        "color": "white",
        "brightness": brightness,
        "repetitions": reps,
        "seconds": 1 / per_second,
    }
    return {"name": "Strobe", "general": {"hello": {"blink": blink}}}


def cli_run(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """``yolo-robot ARGS`` in its own process, as a person types it."""
    return subprocess.run(
        [sys.executable, "-m", "yolo_robot.apps.cli", *args],
        capture_output=True,
        text=True,
        check=False,
        env=env,
    )


def _with_climax(responses: dict[str, Any]) -> dict[str, Any]:
    """Red Fox with a contrast climax of these responses."""
    climax = {"technique": "contrast", "responses": responses}
    return {**RED_SPIKES, "creativity": {**RED_SPIKES["creativity"], "climax": climax}}


# -- the schema ---------------------------------------------------------------------------------
def test_value_slots_are_the_profile_classes_own_defaults_and_parsers() -> None:
    """The form shows what the engine does: each value slot's default is what a profile
    made in Python holds, and a value the slot's parser refuses is refused by the class
    with the parser's own message."""
    instances = {
        "general": character_model.GeneralProfile(),
        "social": character_model.SocialProfile(),
        "creativity": character_model.CreativityProfile(),
        "creativity.rising_action": character_model.PhaseProfile(),
    }
    checked = 0
    for slot in slots():
        owner, _, leaf = slot.path.rpartition(".")
        if slot.kind == "value" and owner in instances:
            value = getattr(instances[owner], leaf)
            assert slot.default == getattr(value, "value", value), slot.path
            bad = "many" if slot.type == "number" else 3
            assert slot.parse is not None
            with pytest.raises(ValueError) as parsed:
                slot.parse(bad)
            with pytest.raises(CharacterError) as refused:
                type(instances[owner])(**{leaf: bad})
            assert refused.value.problems == [f"{leaf}: {parsed.value}"]
            checked += 1
        elif slot.kind != "value" and owner in instances:
            assert hasattr(instances[owner], slot.attribute), slot.path
    assert checked == 6


def test_every_slot_is_a_key_the_loader_reads_and_no_key_is_missing() -> None:
    schema = character_json_schema()
    general = schema["properties"]["general"]["properties"]
    assert set(general) == {f.name for f in dataclasses.fields(character_model.GeneralProfile)} - {
        "name"
    }
    social = schema["properties"]["social"]["properties"]
    assert set(social) == {"attention", "attention_delay", "behaviours"}
    phase = schema["properties"]["creativity"]["properties"]["climax"]["properties"]
    assert set(phase) == {"minutes", "technique", "responses"}
    creativity = schema["properties"]["creativity"]["properties"]
    share = creativity["creative_share"]
    assert (share["minimum"], share["maximum"], share["default"]) == (
        0,
        1,
        character_model.CreativityProfile().creative_share,
    )


def test_the_forms_groups_are_the_files_tables_and_the_page_spells_none() -> None:
    schema = character_json_schema()
    groups = [g["table"] for g in schema["x-groups"]]
    assert groups == ["", "general", "social", "creativity"]
    assert {s["path"].split(".")[0] if "." in s["path"] else "" for s in schema["x-slots"]} == set(
        groups
    )
    page = (REPO / "src" / "yolo_robot" / "web" / "static" / "designer.js").read_text("utf-8")
    assert all(
        g["label"] not in page and (not g["term"] or g["term"] not in page)
        for g in schema["x-groups"]
    )


def test_the_schema_carries_the_engines_ranges_and_kinds() -> None:
    schema = character_json_schema()
    touch = schema["properties"]["general"]["properties"]["minimum_touch_seconds"]
    assert (touch["minimum"], touch["maximum"], touch["default"]) == (0, 3600, 1.0)
    assert touch["x-term"] == "minimumTouchTimeInSeconds"
    blink = schema["$defs"]["blink"]["properties"]
    assert blink["kind"]["enum"] == list(LIGHT_KINDS)
    assert (
        blink["seconds"]["exclusiveMinimum"] == 0
        and blink["seconds"]["maximum"] == MAX_STORY_SECONDS
    )
    assert blink["repetitions"] == {**blink["repetitions"], "minimum": 0, "maximum": 1_000_000}
    assert schema["$defs"]["move"]["properties"]["direction"]["enum"] == [
        "forward",
        "reverse",
        "alternating",
    ]
    assert schema["$defs"]["blink"]["required"] == ["kind", "color"]
    # plain words from the kinds' own declarations, the file's key as the original's term
    assert (blink["kind"]["title"], blink["kind"]["x-term"]) == ("How it lights", "kind")
    for table in ("blink", "move"):
        kind = BEHAVIOR_KINDS[table]
        assert kind.label and all(p.label for p in kind.params), table


# -- checks ---------------------------------------------------------------------------------------
def test_a_draft_with_problems_gets_each_at_its_field_and_no_file() -> None:
    draft = {
        "name": "Bad",
        "general": {"minimum_touch_seconds": -3, "hello": {"blink": {"kind": "instant"}}},
        "creativity": {
            "climax": {"responses": {"every": {"move": {"shape": "circle", "speed": 2000}}}}
        },
    }
    report = draft_report(draft)
    assert report["valid"] is False and "toml" not in report
    where = {p["path"]: p["message"] for p in report["problems"]}
    assert where == {
        "general.minimum_touch_seconds": "must be a number from 0 to 3600, got -3",
        "general.hello.blink.color": "missing (required)",
        "creativity.climax.responses.every.move.speed": "must be a number from 0 to 1000, got 2000",
    }


def test_a_valid_draft_gives_the_file_that_loads_to_the_same_character(tmp_path: Path) -> None:
    draft = _with_climax({"every": {"blink": {"kind": "linear", "color": "blue"}}})
    report = draft_report(draft)
    assert report["valid"] and report["problems"] == [] and report["warnings"] == []
    assert report["file_name"] == "red-fox.toml"
    assert "[creativity.climax.responses.every.blink]" in report["toml"]  # every stays every
    path = tmp_path / report["file_name"]
    path.write_text(report["toml"], encoding="utf-8")
    character, _ = load_draft(draft)
    assert same_character(load_character(path), character)
    done = cli_run("check", str(path))
    assert done.returncode == 0 and ": valid — Red Fox" in done.stdout


def test_the_board_is_the_planners_rule_with_its_gaps_flagged() -> None:
    draft = _with_climax({"loops": {"blink": {"kind": "linear", "color": "blue"}}})
    board = draft_report(draft)["board"]
    rising, climax, falling = board
    spikes = rising["cells"][0]
    assert spikes["shape"] == "spikes" and spikes["technique"] == "mirror"
    assert spikes["answers"] == [
        {
            "shape": "spikes",
            "summary": "red instant light",
            "path": "creativity.rising_action.responses.spikes",
        }
    ]
    assert [c["shape"] for c in rising["cells"] if c["empty"]] == [
        "curved",
        "loops",
        "straight",
        "rect",
        "forward_and_back",
    ]
    loops = climax["cells"][2]
    assert loops["empty"] and "another shape" in loops["note"]  # contrast needs two
    assert all(c["empty"] for c in falling["cells"])


def test_five_flashes_a_second_warn_in_the_designer_and_from_check(tmp_path: Path) -> None:
    report = draft_report(_flashing(5))
    assert report["valid"]
    [warning] = report["warnings"]
    assert warning["path"] == "general.hello.blink"
    assert warning["message"].startswith("flashes 5 times a second at a bright level")
    path = tmp_path / "strobe.toml"
    path.write_text(report["toml"], encoding="utf-8")
    done = cli_run("check", str(path))
    assert done.returncode == 0
    assert f"{path}: warning: general.hello.blink: flashes 5 times a second" in done.stdout


@pytest.mark.parametrize(
    ("draft", "why"),
    [
        (_flashing(3), "three a second is the limit, not beyond it"),
        (_flashing(5, brightness="low"), "dim"),
        (_flashing(5, reps=1), "one flash is no flashing"),
    ],
)
def test_slow_dim_or_single_flashes_do_not_warn(draft: dict[str, Any], why: str) -> None:
    assert draft_report(draft)["warnings"] == [], why


def test_a_flashing_every_answer_warns_once_at_its_own_field() -> None:
    blink = _flashing(6)["general"]["hello"]
    draft = {"name": "S", "creativity": {"climax": {"responses": {"every": blink}}}}
    [warning] = draft_report(draft)["warnings"]
    assert warning["path"] == "creativity.climax.responses.every.blink"


def test_no_shipped_character_flashes_too_fast() -> None:
    for name in list_characters():
        assert find_character(name).warnings() == [], name


# -- the HTTP API --------------------------------------------------------------------------------
@pytest.fixture
def stepped_app(stepped: PanelController) -> Any:
    with TestClient(create_app(stepped), base_url=BASE) as tc:
        yield tc


def test_the_designer_page_and_schema_are_served(stepped_app: TestClient) -> None:
    page = stepped_app.get("/design")
    assert page.status_code == 200 and 'src="static/designer.js"' in page.text
    assert "script-src 'self'" in page.headers["content-security-policy"]
    data = stepped_app.get("/api/design/schema").json()
    assert data["schema"]["x-slots"][0]["path"] == "name"
    assert "mickey" in data["characters"]
    start = stepped_app.get("/api/design/start", params={"name": "mickey"}).json()
    assert start["draft"]["name"] == "Mickey"
    assert "every" in start["draft"]["creativity"]["climax"]["responses"]  # as written
    assert stepped_app.get("/api/design/start", params={"name": "../x"}).status_code == 404


@pytest.mark.parametrize(
    ("body", "error"),
    [
        ("not json", "check: not JSON"),
        ("[1]", "check: the request must be a JSON object"),
        ('{"draft": {}, "x": 1}', "check: unexpected field(s) 'x'"),
        ("{}", "check: missing field 'draft'"),
    ],
)
def test_bad_requests_are_refused_saying_why(
    stepped_app: TestClient, body: str, error: str
) -> None:
    r = stepped_app.post("/api/design/check", content=body)
    assert r.status_code == 400 and r.json()["error"].startswith(error), r.json()


def test_try_it_plays_exactly_that_behaviour_now(
    stepped_app: TestClient, stepped: PanelController, wall: ManualTime
) -> None:
    blink = {"kind": "instant", "color": "#12c0ff", "brightness": "high", "repetitions": 3}
    with connect(stepped_app) as ws:
        ws.until(lambda s: s["status"] == "running", wall=wall)
        r = stepped_app.post(
            "/api/design/try", json={"path": "general.hello", "behaviour": {"blink": blink}}
        )
        assert r.json() == {"playing": "general.hello", "seconds": 3.0}
        s = ws.until(lambda s: s["light"]["emitted"] == "#12c0ff", wall=wall)
        assert s["behavior"]["role"] == "manual"
    bad = {"blink": {**blink, "seconds": -1}}
    r = stepped_app.post("/api/design/try", json={"path": "general.hello", "behaviour": bad})
    assert r.status_code == 422
    assert r.json()["problems"] == [
        {
            "path": "general.hello.blink.seconds",
            "message": f"must be a number > 0 and ≤ {MAX_STORY_SECONDS:g}, got -1",
        }
    ]


def test_use_it_now_starts_a_session_with_the_draft(
    stepped_app: TestClient, stepped: PanelController
) -> None:
    assert stepped_app.post("/api/design/use", json={"draft": RED_SPIKES}).json() == {
        "using": "Red Fox"
    }
    assert stepped.character.name == "Red Fox" and stepped.running
    character, _ = load_draft(RED_SPIKES)
    assert same_character(stepped.character, character)
    bad = stepped_app.post("/api/design/use", json={"draft": {"name": ""}})
    assert bad.status_code == 422 and stepped.character.name == "Red Fox"  # nothing applied


def test_save_writes_into_the_characters_folder_where_every_list_finds_it(
    stepped_app: TestClient, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(CHARACTERS_DIR_ENV, raising=False)
    refused = stepped_app.post("/api/design/save", json={"draft": RED_SPIKES})
    assert refused.status_code == 409 and "no characters folder" in refused.json()["error"]
    folder = tmp_path / "characters"
    monkeypatch.setenv(CHARACTERS_DIR_ENV, str(folder))
    version = stepped_app.get("/api/config").json()["version"]
    r = stepped_app.post("/api/design/save", json={"draft": RED_SPIKES})
    assert r.json()["saved"] == "red-fox"
    assert (folder / "red-fox.toml").is_file()
    config = stepped_app.get("/api/config").json()
    assert "red-fox" in config["characters"] and config["version"] > version
    assert same_character(find_character("red-fox"), load_draft(RED_SPIKES)[0])
    shadow = stepped_app.post("/api/design/save", json={"draft": {"name": "Mickey"}})
    assert shadow.status_code == 409 and "shipped" in shadow.json()["error"]
    listed = cli_run("characters", env={**os.environ, CHARACTERS_DIR_ENV: str(folder)})
    assert "red-fox" in listed.stdout and "[characters folder]" in listed.stdout


def test_the_designer_obeys_the_panels_token() -> None:
    controller = PanelController("neutral", wall=ManualTime())
    try:
        with TestClient(create_app(controller, token="s3cret"), base_url=BASE) as tc:
            assert tc.post("/api/design/use", json={"draft": RED_SPIKES}).status_code == 403
            assert tc.get("/design").status_code == 403
            ok = tc.post("/api/design/check?token=s3cret", json={"draft": RED_SPIKES})
            assert ok.status_code == 200 and ok.json()["valid"]
            cross = tc.post(
                "/api/design/save?token=s3cret",
                json={"draft": RED_SPIKES},
                headers={"origin": "http://evil.example"},
            )
            assert cross.status_code == 403
        assert controller.character.name == "Neutral"
    finally:
        controller.shutdown()


# -- the whole story ------------------------------------------------------------------------------
def test_the_preview_plays_the_whole_arc_through_the_engine() -> None:
    mickey = find_character("mickey")
    story = preview(mickey)
    assert story["end_reason"] == "story_end"
    roles = [b["role"] for b in story["behaviours"]]
    assert roles[:2] == ["puppeteer", "hello"] and roles[-1] == "goodbye"
    assert "creativity" in roles
    first_release = 1.0 + 2.5
    starts = [p["t"] for p in story["phases"]]
    edges = [first_release + mickey.creativity.phase_start(p) for p in Phase.story()]
    assert starts[:3] == pytest.approx(edges, abs=0.03)
    answered = {b["info"].get("shape") for b in story["behaviours"] if b["role"] == "creativity"}
    assert answered >= {"spikes", "circle", "loops"}
    # the light as it changed, in time order, at most every 0.1 s
    times = [t for t, _ in story["lights"]]
    assert times == sorted(times) and min(b - a for a, b in itertools.pairwise(times)) >= 0.099


def test_the_docs_table_of_slots_is_the_table() -> None:
    from tests.web.web_support import REPO
    from yolo_robot.characters.slots import slots_markdown

    assert slots_markdown() in (REPO / "docs" / "web.md").read_text(encoding="utf-8")


def test_the_planners_rules_are_said_beside_the_field_they_come_from() -> None:
    draft = _with_climax({"loops": {"blink": {"kind": "linear", "color": "blue"}}})
    notes = {n["path"]: n["message"] for n in draft_report(draft)["notes"]}
    assert notes["creativity.climax.technique"].startswith("a surprise (contrast) answers")
    assert notes["creativity.rising_action.responses"] == (
        "5 of 7 shapes get no creative answer here (see the shape board)"
    )
    social = {**draft, "social": {"behaviours": [{"move": {"shape": "circle"}}]}}
    report = draft_report(social)
    assert report["notes"][0]["message"].endswith("; a friendly answer may come instead")
    assert [col["social_share"] for col in report["board"]] == [0.5, 0.5, 0.5]


def test_a_file_the_user_opens_becomes_the_draft_as_written(stepped_app: TestClient) -> None:
    text = 'name = "Opened"\n[creativity.climax.responses.every]\nmove = { shape = "loops" }\n'
    r = stepped_app.post("/api/design/open", json={"text": text})
    every = {"every": {"move": {"shape": "loops"}}}
    assert r.json() == {"draft": {"name": "Opened", "creativity": {"climax": {"responses": every}}}}
    refused = stepped_app.post("/api/design/open", json={"text": "name = 'x"})
    assert refused.status_code == 409 and "not a character file" in refused.json()["error"]
    binary = stepped_app.post("/api/design/open", json={"text": "\ufffdPNG\x1a\n"})
    assert binary.json()["error"] == (
        "this is not a character file: not UTF-8 text (a byte that is not text on line 1);"
        " save it as UTF-8"
    )


def test_a_saved_character_is_checked_and_run_by_its_name(tmp_path: Path) -> None:
    from yolo_robot.web.design import save_draft

    path = save_draft(RED_SPIKES, tmp_path)
    env = {**os.environ, CHARACTERS_DIR_ENV: str(tmp_path)}
    assert ": valid — Red Fox" in cli_run("check", "red-fox", env=env).stdout
    ran = cli_run("simulate", "--character", "red-fox", "--scenario", "taps", "-q", env=env)
    assert ran.returncode == 0 and "Red Fox with scenario" in ran.stdout, ran.stderr
    assert path == tmp_path / "red-fox.toml" and oct(path.stat().st_mode & 0o777) == "0o644"


def test_no_mutated_draft_gets_past_the_check_unless_it_loads() -> None:
    """Hostile drafts (types swapped, nulls, huge numbers, strange keys) get problems or a
    file that loads; never an exception."""
    import random

    from yolo_robot.characters import load_character_text
    from yolo_robot.web.design import start_data

    rng = random.Random(27)
    odd: list[Any] = [None, True, -1, 10**400, 1e308, "", "x" * 300, [], {}, [None], {"a": None}]

    def mutate(node: Any) -> Any:
        if isinstance(node, dict) and node and rng.random() < 0.7:
            key = rng.choice(list(node))
            return {**node, key: mutate(node[key])}
        if isinstance(node, list) and node and rng.random() < 0.7:
            i = rng.randrange(len(node))
            return [*node[:i], mutate(node[i]), *node[i + 1 :]]
        return rng.choice(odd)

    for name in list_characters():
        data = start_data(name)
        for _ in range(40):
            report = draft_report(mutate(data))
            if report["valid"]:
                load_character_text(report["toml"])
            else:
                assert report["problems"] and all(p["message"] for p in report["problems"])


def test_a_second_preview_waits_for_the_first_and_big_drafts_are_not_saved(
    stepped_app: TestClient, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import threading

    from yolo_robot.web import design

    started, go = threading.Event(), threading.Event()
    real = design.preview

    def slow(character: Any, seed: int = 0) -> dict[str, Any]:
        started.set()
        go.wait(10)
        return real(character, seed)

    monkeypatch.setattr(design, "preview", slow)
    first: list[Any] = []
    worker = threading.Thread(
        target=lambda: first.append(
            stepped_app.post("/api/design/preview", json={"draft": RED_SPIKES})
        )
    )
    worker.start()
    assert started.wait(10)
    second = stepped_app.post("/api/design/preview", json={"draft": RED_SPIKES})
    go.set()
    worker.join(30)
    assert second.status_code == 409 and "being played already" in second.json()["error"]
    assert first[0].status_code == 200 and first[0].json()["end_reason"] == "story_end"
    big = {**RED_SPIKES, "description": "x" * 9000, "social": {"behaviours": [
        {"blink": {"kind": "instant", "color": "red", "name": "n" * 200}}] * 300}}  # fmt: skip
    with pytest.raises(PanelError, match="larger than 64 KiB"):
        design.save_draft(big, tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_a_preview_too_long_to_play_is_refused_saying_why() -> None:
    from yolo_robot.web.design import MAX_PREVIEW_MINUTES

    long_story = {"name": "Long", "creativity": {"climax": {"minutes": MAX_PREVIEW_MINUTES + 1}}}
    with pytest.raises(PanelError, match="stories of up to 60 minutes"):
        preview(load_draft(long_story)[0])
    slow_touch = {"name": "Slow", "general": {"minimum_touch_seconds": 600}}
    with pytest.raises(PanelError, match="touches for at most 60 s"):
        preview(load_draft(slow_touch)[0])


def test_the_page_words_are_the_vocabularys_and_no_code_term_reaches_a_hint() -> None:
    from yolo_robot.behaviors.motion import PATH_WORDS
    from yolo_robot.vocab import A_SHAPE_WORDS, SHAPE_WORDS, Shape

    schema = character_json_schema()
    words = schema["x-words"]
    assert words["shape"] == {s.value: w for s, w in SHAPE_WORDS.items()}
    assert words["a_shape"] == {s.value: w for s, w in A_SHAPE_WORDS.items()}
    assert words["colour"]["#ff0000"] == "red" and words["colour"]["#808080"] == "grey"
    move = schema["$defs"]["move"]["properties"]
    # the path list: family words as labels, the file's names as values
    assert move["shape"]["x-labels"] == {
        **{s.value: SHAPE_WORDS[s] for s in Shape.drawable()},
        "echo": PATH_WORDS["echo"],
    }
    assert move["shape"]["x-labels"]["echo"] == "replay the child's own path"
    assert move["speed"]["x-hint"] == "percent of full speed, 0–90 (more is driven at 90)"
    hints = [
        p["x-hint"]
        for kind in BEHAVIOR_KINDS
        for p in schema["$defs"][kind]["properties"].values()
        if "x-hint" in p
    ]
    assert len(hints) == sum(len(kind.params) for kind in BEHAVIOR_KINDS.values())
    for hint in hints:
        for code in ("registered", "[r, g, b]", "1000", "spikes", "rect", "curved"):
            assert code not in hint, (code, hint)


def test_the_board_and_its_notes_use_the_familys_words() -> None:
    draft = _with_climax({"loops": {"blink": {"kind": "linear", "color": "blue"}}})
    draft["creativity"]["rising_action"]["responses"]["rect"] = {
        "blink": {"kind": "instant", "color": [1.0, 0.4, 0.0]},
        "move": {"shape": "curved"},
    }
    rising = draft_report(draft)["board"][0]["cells"]
    by_shape = {c["shape"]: c for c in rising}
    assert by_shape["rect"]["answers"][0]["summary"] == "orange instant light + wave move"
    assert by_shape["curved"]["note"] == "no answer for a wave: nothing creative happens"
    assert by_shape["forward_and_back"]["note"].startswith("no answer for a forward-and-back:")
    assert by_shape["loops"]["note"].startswith("no answer for loops:")


def test_the_preview_says_what_the_answer_plays_not_the_shape_it_mirrors() -> None:
    character = load_draft(RED_SPIKES)[0]
    story = preview(character)
    spikes = [
        b
        for b in story["behaviours"]
        if b["role"] == "creativity" and b["info"]["shape"] == "spikes"
    ]
    assert spikes, "the pretend child draws a zig-zag in the beginning"
    assert spikes[0]["words"] == "Answering your zig-zag: red instant light (copying your shape)"
    mickey = [b["words"] for b in preview(find_character("mickey"))["behaviours"]]
    assert mickey[:2] == ["Being held: red instant light", "Saying hello: red ease in light"]
    contrast = preview(
        load_draft(
            _with_climax(
                {
                    "loops": {"blink": {"kind": "linear", "color": "blue"}},
                    "spikes": {"move": {"shape": "echo"}},
                }
            )
        )[0]
    )
    surprised = [
        b["words"]
        for b in contrast["behaviours"]
        if b["role"] == "creativity" and b["info"].get("technique") == "contrast"
    ]
    assert (
        "Answering your zig-zag: blue linear light (a surprise: the answer to loops)" in surprised
    )
    assert (
        "Answering your loops: replay the child's own path move "
        "(a surprise: the answer to a zig-zag)" in surprised
    )


def test_an_answer_longer_than_its_part_or_the_story_warns_in_the_designer_and_check(
    tmp_path: Path,
) -> None:
    long_blink = {
        "kind": "instant",
        "color": "red",
        "brightness": "low",
        "repetitions": 1000,
        "seconds": 1.0,
    }
    draft = {
        "name": "Long",
        "general": {"hello": {"blink": long_blink}},
        "creativity": {
            "rising_action": {"minutes": 5.0, "responses": {"every": {"blink": long_blink}}}
        },
    }
    report = draft_report(draft)
    assert report["valid"]
    assert report["warnings"] == [
        {
            "path": "general.hello",
            "message": "lasts 16.7 min, longer than the whole story (15 min)",
        },
        {
            "path": "creativity.rising_action.responses.every",
            "message": "lasts 16.7 min, longer than its part of the story (5 min)",
        },
    ]
    fine = {**long_blink, "repetitions": 299}  # 299 s: within its 5 minutes
    assert (
        draft_report(
            {
                **draft,
                "general": {},
                "creativity": {
                    "rising_action": {"minutes": 5.0, "responses": {"spikes": {"blink": fine}}}
                },
            }
        )["warnings"]
        == []
    )
    path = tmp_path / "long.toml"
    path.write_text(report["toml"], encoding="utf-8")
    done = cli_run("check", str(path))
    assert done.returncode == 0
    assert (
        f"{path}: warning: creativity.rising_action.responses.spikes: lasts 16.7 min, longer "
        "than its part of the story (5 min)" in done.stdout
    )
