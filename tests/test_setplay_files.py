"""Set-play files: exact round trips, libraries and folders, the schema file, hostile input, FCPortugal s-expressions,
and atomic writes."""

from __future__ import annotations

import json
import os
import textwrap
from pathlib import Path

import pytest

from soccerzoo.envs.engine import atomic
from soccerzoo.envs.engine.atomic import atomic_write_bytes, atomic_write_text
from soccerzoo.envs.full_match.setplays import files
from soccerzoo.envs.full_match.setplays.files import (
    MAX_DEPTH,
    MAX_FILE_BYTES,
    SCHEMA,
    SCHEMA_PATH,
    dumps,
    dumps_library,
    loads,
    loads_setplays,
    parse_sexpr,
    parse_sexprs,
    read_setplay,
    read_setplays,
    setplay_from_dict,
    setplay_to_dict,
    write_library,
    write_setplay,
)
from soccerzoo.envs.full_match.setplays.language import (
    ACTIONS,
    CONDITION_LEAVES,
    CONDITION_OPS,
    LIMITS,
    TRUE,
    Behaviour,
    Condition,
    Placement,
    Region,
    Setplay,
    SetplayError,
    Step,
    check_setplay,
)


# -- set plays built by hand ----------------------------------------------------------------------------
def full_setplay() -> Setplay:
    """Every action, every condition leaf, zone and box regions, nested and/or/not."""
    ours = ("a", "b", "c", "d", "e", "f", "g", "h", "i")
    zone = Region.named("their_back/center_left")
    box = Region(10.5, 14.25, -3.0, 2.0)
    step0_condition = Condition(
        "and",
        (
            Condition("or", (Condition("ball_in", region=zone), Condition("ball_in", region=box))),
            Condition("not", (Condition("player_in", role="o1", region=Region.named("field")),)),
            Condition("can_shoot", role="e"),
            Condition("can_pass", role="b", target="c"),
            Condition("time_after", value=2.5),
            Condition("play_mode", mode="free_kick"),
            Condition("ball_owner", target="us"),
            Condition("or", (Condition("true"), Condition("false"), Condition("ball_owner", target="c"))),
        ),
    )
    step0 = Step(
        id=0,
        wait_time=0.5,
        abort_time=10.0,
        ours=tuple(Placement(r, 5.0 + k, -4.0 + k) for k, r in enumerate(ours)),
        theirs=(Placement("o1", 12.0, 1.0), Placement("o2", 13.5, -0.1)),
        behaviours=(
            Behaviour("a", "move_to", point=(8.0, 2.0)),
            Behaviour("b", "pass_to", target="c"),
            Behaviour("c", "pass_to", point=(11.0, -3.3)),
            Behaviour("d", "dribble", point=(9.0, 0.1)),
            Behaviour("e", "shoot"),
            Behaviour("f", "hold"),
            Behaviour("g", "mark", target="o1"),
            Behaviour("h", "intercept"),
            Behaviour("i", "wait"),
        ),
        next_step=7,
        condition=step0_condition,
    )
    step7 = Step(
        id=7,
        wait_time=0.0,
        abort_time=0.0,
        ours=(Placement("e", 12.0, 0.3),),
        theirs=(),
        behaviours=(Behaviour("e", "shoot"),),
        next_step=None,
        condition=Condition("player_in", role="e", region=Region.named("our_back")),
    )
    return check_setplay(
        Setplay(
            name="full_017",
            play_mode="free_kick",
            kind="offensive",
            ball=(4.958, -3.483),
            our_players=ours,
            their_players=("o1", "o2"),
            abort=Condition("or", (Condition("ball_owner", target="them"), Condition("time_after", value=30.0))),
            steps=(step0, step7),
            invertible=False,
            idea="everything",
            author="spectator_12",
            comment="all the vocabulary\nsecond line, ünïcode",
        )
    )


def small_setplay(name: str = "short_corner_017", ball_y: float = 5.483) -> Setplay:
    return check_setplay(
        Setplay(
            name=name,
            play_mode="corner",
            kind="defensive",
            ball=(14.958, ball_y),
            our_players=("taker", "receiver"),
            their_players=("o1",),
            abort=Condition("false"),
            steps=(
                Step(
                    0,
                    0.5,
                    8.0,
                    (Placement("taker", 14.9, 5.6), Placement("receiver", 12.0, 4.0)),
                    (Placement("o1", 12.5, 3.5),),
                    (Behaviour("taker", "pass_to", target="receiver"), Behaviour("receiver", "move_to", point=(12, 3))),
                    1,
                    Condition("ball_owner", target="receiver"),
                ),
                Step(1, 0, 4, (Placement("receiver", 12, 3),), (), (), None, TRUE),
            ),
        )
    )


def small_dict() -> dict:
    return setplay_to_dict(small_setplay())


def write_json(tmp_path: Path, value, name: str = "play.json") -> Path:
    path = tmp_path / name
    path.write_text(value if isinstance(value, str) else json.dumps(value), encoding="utf-8")
    return path


def assert_error(path: Path, where: str, *words: str, call=read_setplay) -> SetplayError:
    """Reading ``path`` fails with a SetplayError naming the file and the place."""
    with pytest.raises(SetplayError) as info:
        call(path)
    err = info.value
    assert err.source == str(path)
    assert path.name in str(err)
    assert err.where == where, str(err)
    assert where in str(err)
    for w in words:
        assert w in str(err), str(err)
    return err


# -- round trips -----------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "make",
    [full_setplay, small_setplay, lambda: full_setplay().mirrored(), lambda: small_setplay().mirrored()],
    ids=["full", "small", "full_mirrored", "small_mirrored"],
)
def test_round_trip_exact(tmp_path, make):
    sp = make()
    path = tmp_path / "sub" / "dir" / "play.json"  # parent folders are created
    write_setplay(sp, path)
    back = read_setplay(path)
    assert back == sp
    assert loads(dumps(sp)) == sp
    assert setplay_from_dict(setplay_to_dict(sp)) == sp
    text = path.read_text(encoding="utf-8")
    assert text.endswith("}\n") and text == dumps(back)  # stable: writing what was read gives the same text
    assert max(len(line) for line in text.splitlines()) <= 120


def test_round_trip_awkward_floats():
    awkward = [0.1 + 0.2, -0.0, 1e-300, 15.999999999999998, 2.0 / 3.0, -7.000000000000001, 5e-324]
    sp = small_setplay()
    steps = tuple(
        Step(
            i,
            abs(x) / 3.0,
            600.0 - 1e-13,
            (Placement("taker", x, -x),),
            (),
            (Behaviour("taker", "move_to", point=(x, x)),),
            i + 1,
        )
        for i, x in enumerate(awkward)
    )
    steps = steps[:-1] + (Step(len(awkward) - 1, 0.0, 0.0, (Placement("taker", 1.0, 1.0),), (), (), None),)
    sp = Setplay(sp.name, sp.play_mode, sp.kind, (awkward[0], awkward[1]), ("taker",), (), TRUE, steps)
    back = loads(dumps(check_setplay(sp)))
    assert back == sp
    for a, b in zip(sp.steps, back.steps):  # bit for bit, not merely equal
        assert repr(a.ours[0].x) == repr(b.ours[0].x)
        assert repr(a.behaviours[0].point if a.behaviours else None) == repr(
            b.behaviours[0].point if b.behaviours else None
        )


def test_mirrored_zone_is_the_named_mirror_zone():
    # Region.mirrored of a named zone is exactly Region.named of the mirrored zone, written as a plain zone
    region = Region.named("our_back/far_right").mirrored()
    assert region == Region.named("our_back/far_left")
    sp = full_setplay().mirrored()
    text = dumps(sp)
    condition = json.loads(text)["steps"][0]["condition"]
    assert condition["children"][0]["children"][0]["region"] == {"zone": "their_back/center_right"}
    assert condition["children"][1]["children"][0]["region"] == {"zone": "field"}
    assert loads(text) == sp


def test_integers_accepted_as_floats_and_converted():
    d = small_dict()
    d["ball"] = [14, 5]
    d["steps"][0]["wait_time"] = 1
    d["steps"][0]["ours"][0]["x"] = 14
    sp = setplay_from_dict(d)
    assert sp.ball == (14.0, 5.0) and type(sp.ball[0]) is float
    assert type(sp.steps[0].wait_time) is float and type(sp.steps[0].ours[0].x) is float
    assert type(small_setplay().steps[1].ours[0].x) is int  # built with an int ...
    assert type(loads(dumps(small_setplay())).steps[1].ours[0].x) is float  # ... written and read as a float


def test_defaults_of_optional_keys(tmp_path):
    path = write_json(
        tmp_path,
        {
            "format": "soccerzoo-setplay",
            "version": 1,
            "name": "minimal",
            "play_mode": "play_on",
            "kind": "offensive",
            "ball": [0, 0],
            "our_players": ["a"],
            "steps": [
                {"id": 3, "wait_time": 0, "abort_time": 0, "ours": [{"role": "a", "x": 0, "y": 0}], "behaviours": []}
            ],
        },
    )
    sp = read_setplay(path)
    assert sp.invertible is True and sp.idea == sp.author == sp.comment == ""
    assert sp.their_players == () and sp.abort == Condition("false")
    assert sp.steps[0].theirs == () and sp.steps[0].condition == TRUE and sp.steps[0].next_step is None
    assert read_setplay(path) == loads(dumps(sp))


def test_docstring_json_example_is_valid():
    lines = files.__doc__.split("A complete example, two steps of a short corner::\n", 1)[1].split("\n")
    block = []
    for line in lines:
        if line.strip() and not line.startswith("    "):
            break
        block.append(line)
    sp = loads(textwrap.dedent("\n".join(block)), "docstring")
    assert sp.name == "short_corner" and len(sp.steps) == 2 and sp.their_players == ("keeper",)
    assert sp.steps[1].condition.children[1].children[0].region == Region.named("their_back")


# -- libraries and folders ---------------------------------------------------------------------------------
def test_library_round_trip(tmp_path):
    setplays = [full_setplay(), small_setplay(), small_setplay().mirrored()]
    path = tmp_path / "lib.json"
    write_library(setplays, path)
    assert read_setplays(path) == setplays
    assert loads_setplays(dumps_library(setplays)) == setplays
    data = json.loads(path.read_text())
    assert data["format"] == "soccerzoo-setplay-library" and "format" not in data["setplays"][0]
    # entries may carry their own format and version
    data["setplays"][1] |= {"format": "soccerzoo-setplay", "version": 1}
    assert read_setplays(write_json(tmp_path, data, "lib2.json")) == setplays
    assert read_setplays(write_json(tmp_path, dumps_library([]), "empty.json")) == []
    assert loads_setplays(dumps(small_setplay())) == [small_setplay()]


def test_library_errors_name_the_entry(tmp_path):
    data = json.loads(dumps_library([small_setplay(), small_setplay()]))
    data["setplays"][1]["steps"][0]["behaviours"][0]["action"] = "kick"
    path = write_json(tmp_path, data, "lib.json")
    assert_error(path, "setplays[1].steps[0].behaviours[0].action", "unknown behaviour", call=read_setplays)
    data["setplays"][1] = dict(small_dict(), version=2)
    assert_error(write_json(tmp_path, data, "lib.json"), "setplays[1].version", call=read_setplays)
    # a library is not one set play
    assert_error(write_json(tmp_path, dumps_library([small_setplay()]), "one.json"), "format", "read_setplays")


def test_folder_reading(tmp_path):
    folder = tmp_path / "plays"
    write_setplay(small_setplay("b_play"), folder / "b.json")
    write_library([small_setplay("c1"), small_setplay("c2")], folder / "c.json")
    (folder / "a.sexp").write_text(FULL_SEXP)
    (folder / "notes.txt").write_text("not a set play")
    (folder / ".hidden.json").write_text("{ broken")
    (folder / "sub.json").mkdir()  # a folder, not a file
    write_setplay(small_setplay("nested"), folder / "deeper" / "d.json")  # not recursive
    names = [sp.name for sp in read_setplays(folder)]
    assert names == ["corner_near_post", "b_play", "c1", "c2"]
    assert read_setplays(str(folder)) == read_setplays(folder)


def test_empty_folder_is_an_error(tmp_path):
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(SetplayError, match="no set-play files") as info:
        read_setplays(tmp_path)
    assert info.value.source == str(tmp_path)


def test_bad_file_in_folder_names_the_file(tmp_path):
    write_setplay(small_setplay(), tmp_path / "a.json")
    bad = write_json(tmp_path, dict(small_dict(), kind="sideways"), "b.json")
    assert_error(bad, "kind", "sideways", call=lambda _: read_setplays(tmp_path))


# -- schema -------------------------------------------------------------------------------------------------
def test_schema_file_in_sync():
    text = SCHEMA_PATH.read_text(encoding="utf-8")
    assert text == json.dumps(SCHEMA, indent=2) + "\n", (
        "rerun: python -m soccerzoo.envs.full_match.setplays.files --write-schema"
    )
    assert json.loads(text) == SCHEMA


def test_schema_covers_the_vocabulary():
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    leaves = [v["if"]["properties"]["op"].get("const") for v in SCHEMA["$defs"]["condition"]["allOf"]]
    assert set(CONDITION_LEAVES) <= set(leaves)
    assert SCHEMA["$defs"]["condition"]["properties"]["op"]["enum"] == [*CONDITION_OPS, *CONDITION_LEAVES]
    actions = [v["if"]["properties"]["action"]["const"] for v in SCHEMA["$defs"]["behaviour"]["allOf"]]
    assert actions == list(ACTIONS)
    assert SCHEMA["$defs"]["region"]["properties"]["zone"]["enum"] == files.zone_names()
    assert set(SCHEMA["properties"]) == set(small_dict())
    assert set(SCHEMA["$defs"]["step"]["properties"]) == set(small_dict()["steps"][0])


# -- hostile and malformed files -----------------------------------------------------------------------------
def test_file_too_large(tmp_path):
    path = tmp_path / "big.json"
    path.write_bytes(b" " * (MAX_FILE_BYTES + 1))
    assert_error(path, "", "limit", str(MAX_FILE_BYTES))
    write_setplay(small_setplay(), path)
    assert_error(path, "", "limit", call=lambda p: read_setplays(p, max_bytes=100))
    assert read_setplays(path, max_bytes=10_000) == [small_setplay()]


def test_not_utf8(tmp_path):
    path = tmp_path / "latin1.json"
    path.write_bytes(b'{\n  "name": "caf\xe9"}')
    assert_error(path, "line 2, column 15", "not UTF-8", "0xe9")
    path.write_bytes(b"\xef\xbb\xbf" + dumps(small_setplay()).encode())  # a byte-order mark is fine
    assert read_setplay(path) == small_setplay()


def test_invalid_json_reports_line_and_column(tmp_path):
    text = dumps(small_setplay()).replace('"kind": "defensive",', '"kind": "defensive"', 1)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if '"kind"' in s) + 1
    err = assert_error(write_json(tmp_path, text), f"line {line}, column 3", "invalid JSON", "delimiter")
    assert err.message.startswith("invalid JSON")
    assert_error(write_json(tmp_path, ""), "line 1, column 1", "invalid JSON")
    assert_error(write_json(tmp_path, "{} {}"), "line 1, column 4", "Extra data")


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e999"])
def test_non_finite_numbers(tmp_path, literal):
    text = json.dumps(small_dict()).replace('"wait_time": 0.5', f'"wait_time": {literal}')
    assert_error(write_json(tmp_path, text), "steps[0].wait_time", "number")


def test_huge_integer(tmp_path):
    text = json.dumps(small_dict()).replace('"id": 0', '"id": ' + "9" * 5000)
    assert_error(write_json(tmp_path, text), "steps[0].id", "5000 digits")


def test_duplicate_keys(tmp_path):
    text = json.dumps(small_dict()).replace('"x": 14.9', '"x": 14.9, "x": 1.0')
    assert_error(write_json(tmp_path, text), "steps[0].ours[0].x", "twice")
    text = json.dumps(small_dict()).replace('"kind": "defensive"', '"kind": "defensive", "kind": "offensive"')
    assert_error(write_json(tmp_path, text), "kind", "twice")


def test_nesting_too_deep(tmp_path):
    assert_error(write_json(tmp_path, "[" * 100_000), f"line 1, column {MAX_DEPTH + 1}", "deeper")
    assert_error(
        write_json(tmp_path, '{"a": ' * 5000 + "1" + "}" * 5000), f"line 1, column {6 * MAX_DEPTH + 1}", "deeper"
    )
    # brackets inside strings are not nesting
    d = small_dict()
    d["comment"] = "[" * 1000 + "{" * 1000
    assert read_setplay(write_json(tmp_path, d)).comment == d["comment"]


def test_deep_conditions(tmp_path):
    def nested(depth):
        c = {"op": "true"}
        for _ in range(depth - 1):
            c = {"op": "not", "children": [c]}
        return c

    d = small_dict()
    d["steps"][0]["condition"] = nested(LIMITS["condition_depth"])  # the deepest allowed: fits MAX_DEPTH in a library
    assert read_setplays(write_json(tmp_path, {"format": "soccerzoo-setplay-library", "version": 1, "setplays": [d]}))
    d["steps"][0]["condition"] = nested(LIMITS["condition_depth"] + 1)
    where = "steps[0].condition" + ".children[0]" * LIMITS["condition_depth"]
    assert_error(write_json(tmp_path, d), where, "deeper")


def test_cyclic_and_deep_python_dicts_do_not_recurse():
    d = small_dict()
    cycle = {"op": "not"}
    cycle["children"] = [cycle]
    d["abort"] = cycle
    with pytest.raises(SetplayError, match="deeper"):
        setplay_from_dict(d, "made.json")


@pytest.mark.parametrize(
    "edit, where, words",
    [
        (lambda d: d["steps"].extend([d["steps"][1]] * 40), "steps", ["42 items", "limit of 32"]),
        (lambda d: d["our_players"].extend(f"p{i}" for i in range(11)), "our_players", ["limit of 11"]),
        (lambda d: d["steps"][0].update(behaviours=[{}] * 100_000), "steps[0].behaviours", ["100000 items"]),
        (lambda d: d["steps"][0].update(ours=[{}] * 12), "steps[0].ours", ["limit of 11"]),
        (lambda d: d.update(name="n" * 100_000), "name", ["100000 characters"]),
        (lambda d: d.update(comment="c" * 4097), "comment", ["limit of 4096"]),
        (lambda d: d.update(author="\ud800"), "author", ["surrogate"]),
        (lambda d: d["steps"][0]["condition"].update(op="x" * 10**6), "steps[0].condition.op", ["1000000 characters"]),
        (
            lambda d: d["steps"][0].update(condition={"op": "or", "children": [{"op": "true"}] * 300}),
            "steps[0].condition.children",
            ["300 items"],
        ),
        (
            lambda d: [s.update(condition={"op": "or", "children": [{"op": "true"}] * 150}) for s in d["steps"]],
            "",
            ["303 nodes"],
        ),  # with the abort condition
    ],
    ids=["steps", "players", "behaviours", "placements", "name", "comment", "surrogate", "op", "children", "nodes"],
)
def test_absurd_sizes(tmp_path, edit, where, words):
    d = small_dict()
    edit(d)
    err = assert_error(write_json(tmp_path, d), where, *words)
    assert len(str(err)) < 500  # never the whole hostile value


def test_unknown_behaviour(tmp_path):
    d = small_dict()
    d["steps"][0]["behaviours"][1]["action"] = "moonwalk"
    assert_error(write_json(tmp_path, d), "steps[0].behaviours[1].action", "unknown behaviour", "moonwalk")


def test_unknown_condition(tmp_path):
    d = small_dict()
    d["steps"][0]["condition"] = {"op": "and", "children": [{"op": "true"}, {"op": "ball_near"}]}
    assert_error(write_json(tmp_path, d), "steps[0].condition.children[1].op", "unknown condition", "ball_near")


def test_condition_fields_checked(tmp_path):
    d = small_dict()
    d["abort"] = {"op": "ball_owner", "target": "them", "region": {"zone": "field"}}
    assert_error(write_json(tmp_path, d), "abort.region", "unknown key", "'target'")
    d["abort"] = {"op": "player_in", "role": "o1"}
    assert_error(write_json(tmp_path, d), "abort", "missing key 'region'")
    d["abort"] = {"op": "ball_in", "region": {"zone": "their_back/left_wing"}}
    assert_error(write_json(tmp_path, d), "abort.region.zone", "unknown zone")
    d["abort"] = {"op": "ball_in", "region": {}}
    assert_error(write_json(tmp_path, d), "abort.region", "zone")
    d["abort"] = {"op": "ball_in", "region": {"box": [1, 2, 3]}}
    assert_error(write_json(tmp_path, d), "abort.region.box", "x_min")
    d["abort"] = {"op": "ball_in", "region": {"box": [2, 1, 3, 4]}}
    assert_error(write_json(tmp_path, d), "abort.region", "x_min must not exceed x_max")
    d["abort"] = {"op": "ball_owner", "target": "nobody"}
    assert_error(write_json(tmp_path, d), "abort.target", "nobody")
    d["abort"] = {"op": "not", "children": [{"op": "true"}, {"op": "false"}]}
    assert_error(write_json(tmp_path, d), "abort.children", "a list of one condition", "2 items")
    d["abort"] = {"op": "and", "children": [{"op": "true"}]}
    assert_error(write_json(tmp_path, d), "abort.children", "1 items, fewer than the 2 needed")


def test_cycle_of_steps(tmp_path):
    d = small_dict()
    d["steps"][1]["next_step"] = 0
    assert_error(write_json(tmp_path, d), "steps[1].next_step", "cycle")
    d["steps"][1]["next_step"] = 5
    assert_error(write_json(tmp_path, d), "steps[1].next_step", "no step has id 5")


@pytest.mark.parametrize(
    "edit, where, words",
    [
        (lambda d: d["steps"].__setitem__(0, []), "steps[0]", ["must be an object", "a list"]),
        (lambda d: d.update(steps={"0": {}}), "steps", ["must be a list", "an object"]),
        (lambda d: d["steps"][0]["ours"][0].update(x="14.9"), "steps[0].ours[0].x", ["number", "string"]),
        (lambda d: d["steps"][0]["ours"][0].update(y=True), "steps[0].ours[0].y", ["number", "true"]),
        (lambda d: d["steps"][0].update(wait_time=None), "steps[0].wait_time", ["number", "null"]),
        (lambda d: d.update(invertible=1), "invertible", ["true or false"]),
        (lambda d: d["steps"][0].update(id=0.5), "steps[0].id", ["integer", "0.5"]),  # 0.0 is JSON Schema's 0
        (lambda d: d["steps"][0].update(id=10_000), "steps[0].id", ["integer in 0..9999"]),
        (lambda d: d["steps"][0].update(next_step="1"), "steps[0].next_step", ["integer"]),
        (lambda d: d.update(version="1"), "version", ["version 1"]),
        (lambda d: d.update(version=True), "version", ["version 1"]),
        (lambda d: d.update(version=2), "version", ["version 1"]),
        (lambda d: d.update(format="soccerzoo-setplays"), "format", ["soccerzoo-setplay"]),
        (lambda d: d.update(ball=[1, 2, 3]), "ball", ["pair"]),
        (lambda d: d.update(ball="centre"), "ball", ["pair"]),
        (lambda d: d.update(our_players="taker"), "our_players", ["list"]),
        (lambda d: d["our_players"].__setitem__(0, 7), "our_players[0]", ["string"]),
        (lambda d: d["steps"][0]["behaviours"][1].update(point=[1, "2"]), "steps[0].behaviours[1].point[1]", []),
        (lambda d: d.update(abort=["or"]), "abort", ["condition"]),
        (lambda d: d.update(abort={"op": 3}), "abort.op", ["string"]),
        (lambda d: d["steps"][0].update(colour="red"), "steps[0].colour", ["unknown key"]),
        (lambda d: d.update(notes="x"), "notes", ["unknown key"]),
        (lambda d: d.pop("kind"), "", ["missing key 'kind'"]),
        (lambda d: d.pop("format"), "", ["missing key 'format'"]),
        (lambda d: d["steps"][1].pop("ours"), "steps[1]", ["missing key 'ours'"]),
        (lambda d: d["steps"][0]["behaviours"][0].pop("role"), "steps[0].behaviours[0]", ["missing key 'role'"]),
        (lambda d: d["steps"][0]["behaviours"][0].pop("target"), "steps[0].behaviours[0]", ["exactly one"]),
        (lambda d: d["steps"][0]["ours"][0].update(role="ghost"), "steps[0].ours[0].role", ["ghost"]),
        (lambda d: d.update(play_mode="penalty"), "play_mode", ["penalty"]),
    ],
)
def test_wrong_types_and_keys(tmp_path, edit, where, words):
    d = small_dict()
    edit(d)
    assert_error(write_json(tmp_path, d), where, *words)


@pytest.mark.parametrize("text", ["[]", "3", '"set play"', "null"])
def test_top_level_not_an_object(tmp_path, text):
    assert_error(write_json(tmp_path, text), "", "one JSON object")


def test_setplay_from_dict_strict_on_python_values():
    with pytest.raises(SetplayError, match="keys must be strings"):
        setplay_from_dict({1: "x"})
    d = small_dict()
    d["ball"] = (10**400, 0)
    with pytest.raises(SetplayError, match="too large") as info:
        setplay_from_dict(d, "made.json")
    assert info.value.where == "ball[0]" and info.value.source == "made.json"
    d = small_dict()
    d["steps"][0]["id"] = 10**5000  # repr would refuse it
    with pytest.raises(SetplayError, match="too large an integer") as info:
        setplay_from_dict(d)
    assert info.value.where == "steps[0].id"
    d = small_dict()
    d["name"] = 10**5000
    with pytest.raises(SetplayError, match="name: is too large an integer"):
        setplay_from_dict(d)
    d["name"] = 7
    with pytest.raises(SetplayError, match="name: must be a string, got 7"):
        setplay_from_dict(d)
    d = small_dict()
    d["steps"][0]["ours"] = tuple(d["steps"][0]["ours"])  # tuples read as lists
    assert setplay_from_dict(d) == small_setplay()


def test_integral_float_is_an_integer_as_in_json_schema():
    d = small_dict()
    d["steps"][0]["id"], d["steps"][0]["next_step"], d["steps"][1]["id"] = 0.0, 1.0, 1.0
    sp = setplay_from_dict(d)
    assert sp == small_setplay() and type(sp.steps[0].id) is int and type(sp.steps[0].next_step) is int


def test_missing_file_and_not_a_file(tmp_path):
    assert_error(tmp_path / "nope.json", "", "no such file")
    folder = tmp_path / "dir.json"
    folder.mkdir()
    assert_error(folder, "", "not a regular file")


def test_writing_an_invalid_setplay_is_refused(tmp_path):
    bad = Setplay("x", "corner", "offensive", (0, 0), ("a",), (), TRUE, ())
    with pytest.raises(SetplayError, match="at least one step"):
        write_setplay(bad, tmp_path / "x.json")
    bad_zone = Region(0.0, 1.0, 0.0, 1.0, zone="moon")
    sp = small_setplay()
    sp = Setplay(sp.name, sp.play_mode, sp.kind, sp.ball, sp.our_players, sp.their_players,
                 Condition("ball_in", region=bad_zone), sp.steps)  # fmt: skip
    with pytest.raises(SetplayError) as info:
        write_library([small_setplay(), sp], tmp_path / "x.json")
    assert info.value.where == "setplays[1].abort.region.zone"
    assert not list(tmp_path.iterdir())


def test_command_line_check(tmp_path, capsys):
    good = tmp_path / "good.json"
    write_setplay(small_setplay(), good)
    assert files.main([str(good)]) == 0
    bad = write_json(tmp_path, "{", "bad.json")
    assert files.main([str(good), str(bad)]) == 1
    assert "bad.json: line 1, column 2" in capsys.readouterr().err


# -- FCPortugal s-expressions -----------------------------------------------------------------------------------
FULL_SEXP = """\
; A near-post corner in FCPortugal's setplay language, with SoccerZoo's :playMode, :kind and :ball.
(setplay :name corner_near_post :id 12 :invertible false :version "1.0"
  :comment (near post corner with a decoy)
  :playMode corner :kind offensive :ball (pt :x 14.8 :y 9.8)
  :author "spectator_3"
  :players (list (playerRole :roleName taker) (playerRole :roleName striker)
                 (playerRole :roleName decoy) (playerRole :roleName opp_keeper))
  :abortCond (or (bowner :team opp) (bpos :region (rec :x1 -15 :y1 -10 :x2 0 :y2 10)))
  :parameters (list)
  :steps (seq
    (step :id 1 :waitTime 1 :abortTime 12
      :participants (list (at (playerRole :roleName taker) (pt :x 14.8 :y 9.8))
                          (at (playerRole :roleName striker) (pt :x 11 :y 4.5))
                          (at (playerRole :roleName decoy) (pt :x 10.0 :y -2))
                          (at (playerRole :roleName opp_keeper) (pt :x 14.5 :y 0))
                          (at (player :team opp :number 4) (pt :x 12 :y 3)))
      :leadPlayer (playerRole :roleName taker)
      :transitions (list
        (abort :condition (time :value 11))
        (nextStep :id 2
          :condition (and (bowner :players (list (playerRole :roleName striker)))
                          (not (playm play_on))
                          (canPassPl :from (playerRole :roleName taker) :to (list (playerRole :roleName striker))))
          :directives (list
            (do :players (list (playerRole :roleName taker))
                :actions (list (bto :players (list (playerRole :roleName striker)) :type fast) (hold)))
            (do :players (list (playerRole :roleName striker)) :actions (list (pos :region (pt :x 12.0 :y 3.5))))
            (do :players (list (playerRole :roleName decoy))
                :actions (list (mark :players (list (player :team opp :number 4)))))))
        (nextStep :id 3 :condition (true))))
    (step :id 2 :waitTime 0 :abortTime 6
      :participants (list (at (playerRole :roleName striker) (pt :x 12 :y 3.5))
                          (at (playerRole :roleName decoy) (pt :x 10 :y -2)))
      :transitions (list
        (finish :condition (or (canShoot :players (list (playerRole :roleName striker)))
                               (ppos :players (list (playerRole :roleName striker)) :min 1 :max 11
                                     :region (zone :name their_back/center_left))
                               (CondTime :value 5.5))
          :directives (list
            (do :players (list (playerRole :roleName striker)) :actions (list (dribble :region (pt :x 13 :y 2))))
            (do :players (list (playerRole :roleName decoy)) :actions (list (bto :region (pt :x 13 :y 0))))))))))
"""


def test_sexpr_full_example():
    sp = parse_sexpr(FULL_SEXP, "corner.sexp")
    assert sp.name == "corner_near_post" and sp.play_mode == "corner" and sp.kind == "offensive"
    assert sp.ball == (14.8, 9.8) and sp.invertible is False and sp.author == "spectator_3"
    assert sp.comment == "near post corner with a decoy"
    assert sp.our_players == ("taker", "striker", "decoy")
    assert sp.their_players == ("opp_keeper", "opp4")
    assert sp.abort == Condition(
        "or",
        (Condition("ball_owner", target="them"), Condition("ball_in", region=Region(-15.0, 0.0, -10.0, 10.0))),
    )
    s1, s2 = sp.steps
    assert (s1.id, s1.wait_time, s1.abort_time, s1.next_step) == (1, 1.0, 12.0, 2)
    assert [p.role for p in s1.ours] == ["taker", "striker", "decoy"]
    assert s1.theirs == (Placement("opp_keeper", 14.5, 0.0), Placement("opp4", 12.0, 3.0))
    assert s1.behaviours == (
        Behaviour("taker", "pass_to", target="striker"),  # the first action of the list
        Behaviour("striker", "move_to", point=(12.0, 3.5)),
        Behaviour("decoy", "mark", target="opp4"),
    )
    assert s1.condition == Condition(
        "and",
        (
            Condition("ball_owner", target="striker"),
            Condition("not", (Condition("play_mode", mode="play_on"),)),
            Condition("can_pass", role="taker", target="striker"),
        ),
    )
    assert s2.next_step is None
    assert s2.behaviours == (
        Behaviour("striker", "dribble", point=(13.0, 2.0)),
        Behaviour("decoy", "pass_to", point=(13.0, 0.0)),
    )
    assert s2.condition.children == (
        Condition("can_shoot", role="striker"),
        Condition("player_in", role="striker", region=Region.named("their_back/center_left")),
        Condition("time_after", value=5.5),
    )
    # what was read can be written as JSON and read back
    assert loads(dumps(sp)) == sp


def test_sexpr_defaults_and_simple_actions():
    text = """(setplay :name kick :players (list (playerRole :roleName a) (playerRole :roleName b))
      :steps (seq (step :id 0 :participants (list (at (playerRole :roleName b) (pt :x -1 :y 2))
                                                  (at (playerRole :roleName a) (pt :x 0 :y 0.5)))
        :transitions (list (finish :directives (list
          (do :players (list (playerRole :roleName a)) :actions (list (shoot)))
          (do :players (list (playerRole :roleName b)) :actions (list (stop)))))))))"""
    sp = parse_sexpr(text)
    assert (sp.play_mode, sp.kind, sp.invertible, sp.abort) == ("play_on", "offensive", True, Condition("false"))
    assert sp.ball == (0.0, 0.5)  # where the first step places the first of our players
    step = sp.steps[0]
    assert (step.wait_time, step.abort_time, step.condition) == (0.0, 0.0, TRUE)
    assert step.behaviours == (Behaviour("a", "shoot"), Behaviour("b", "wait"))
    for action in ("hold", "intercept", "wait"):
        assert parse_sexpr(text.replace("(shoot)", f"({action})")).steps[0].behaviours[0].action == action
    point = parse_sexpr(text.replace("(finish", "(finish :condition (bpos :region (pt :x 3 :y 4))"))
    assert point.steps[0].condition.region == Region.around(3.0, 4.0, files.POINT_RADIUS)


def test_sexpr_file_in_read_setplays(tmp_path):
    path = tmp_path / "plays.sexp"
    path.write_text(FULL_SEXP + "\n" + FULL_SEXP.replace("corner_near_post", "second"))
    assert [sp.name for sp in read_setplays(path)] == ["corner_near_post", "second"]
    with pytest.raises(SetplayError, match="2 forms"):
        read_setplay(path)
    big = tmp_path / "big.sexp"
    big.write_text(FULL_SEXP + " " * MAX_FILE_BYTES)  # max_bytes reaches the s-expression reader too
    assert_error(big, "", "limit", call=read_setplays)
    assert read_setplays(big, max_bytes=2 * MAX_FILE_BYTES) == [parse_sexpr(FULL_SEXP)]
    path.write_text(FULL_SEXP)
    assert read_setplay(path) == parse_sexpr(FULL_SEXP)


def test_sexpr_several_setplays_errors_name_the_setplay():
    second = FULL_SEXP.replace("corner_near_post", "second").replace("(nextStep :id 2\n", "(nextStep :id 1\n")
    assert [sp.name for sp in parse_sexprs(FULL_SEXP + FULL_SEXP.replace("corner_near_post", "b"))] == [
        "corner_near_post",
        "b",
    ]
    with pytest.raises(SetplayError, match="cycle") as info:
        parse_sexprs(FULL_SEXP + second, "two.sexp")
    assert info.value.where == "setplays[1].steps[0].next_step" and info.value.source == "two.sexp"


def line_col(text: str, mark: str) -> str:
    """``line L, column C`` of the first ``mark`` in ``text`` (as the readers report places)."""
    pos = text.index(mark)
    return f"line {text.count(chr(10), 0, pos) + 1}, column {pos - (text.rfind(chr(10), 0, pos) + 1) + 1}"


@pytest.mark.parametrize(
    "old, new, mark, words",
    [
        ("(pt :x 11 :y 4.5))", "(pt :x 11 :y 4.5)", "(setplay", ["never closed"]),  # the outermost '(' is left open
        (
            "(bto :players (list (playerRole :roleName striker)) :type fast)",
            "(clear :region (pt :x 0 :y 0))",
            "(clear",
            ["unsupported action (clear"],
        ),
        ("(mark :players", "(markl :players", "(markl", ["unsupported action (markl"]),
        (
            "(bowner :team opp)",
            "(CondClearPassToRegion :region (pt :x 1 :y 1))",
            "(CondClear",
            ["unsupported condition"],
        ),
        (
            "(do :players (list (playerRole :roleName decoy))\n",
            "(dont :players (list (playerRole :roleName decoy))\n",
            "(dont",
            ["unsupported directive (dont"],
        ),
        (":leadPlayer", ":leader", "(step :id 1", ["unknown or unsupported keyword :leader"]),
        ("(pt :x 14.5 :y 0)", "(rec :x1 1 :y1 1 :x2 2 :y2 2)", "(rec :x1 1", ["expected a point"]),
        (
            "(playerRole :roleName decoy) (playerRole :roleName opp_keeper)",
            "(playerRole :roleName opp_keeper)",
            "(playerRole :roleName decoy)",
            ["'decoy' is not one of the set play's :players"],
        ),
        (":waitTime 1 ", ":waitTime nan ", "nan", ["expected a number, got 'nan'"]),
        (
            "(at (playerRole :roleName taker) (pt :x 14.8 :y 9.8))",
            "(playerRole :roleName taker)",
            "(playerRole :roleName taker)\n",
            ["needs a position"],
        ),
        ("(nextStep :id 2", "(goto :id 2", "(goto", ["unsupported transition (goto"]),
        (':author "spectator_3"', ':author "spectator_3', '"spectator_3', ["unterminated string"]),
        ("(list)", "(list (d :type decimal))", "(list (d :type", ["parameters are not supported"]),
        ("(setplay :name corner_near_post", "(setplay :name", ":name", ["keyword :name has no value"]),
        ("(bowner :team opp)", "(bowner :team opp :team our)", ":team our", ["given twice"]),
        ("(player :team opp :number 4) (pt", "(player :team our :number 4) (pt", "(player :team our", ["concrete"]),
        ("(playm play_on)", "(playm penalty)", "penalty", ["unknown play mode 'penalty'"]),
        ("(pt :x 13 :y 2))", "(pt :x 13 :y 2) :power 3)", "(dribble", ["unknown or unsupported keyword :power"]),
        ("(CondTime :value 5.5)", "(CondTime :value 5.5 6)", "(CondTime", ["takes 0 argument(s)"]),
        (":invertible false", ":invertible maybe", "maybe", ["true or false"]),
    ],
)
def test_sexpr_errors(old, new, mark, words):
    assert FULL_SEXP.count(old) >= 1, old
    text = FULL_SEXP.replace(old, new, 1)
    with pytest.raises(SetplayError) as info:
        parse_sexpr(text, "corner.sexp")
    err = info.value
    assert err.source == "corner.sexp" and "corner.sexp" in str(err)
    assert err.where == line_col(text, mark), str(err)
    for w in words:
        assert w in str(err), str(err)


def test_sexpr_stray_closing_parenthesis():
    with pytest.raises(SetplayError, match="closes nothing") as info:
        parse_sexpr(FULL_SEXP + ")\n", "corner.sexp")
    assert info.value.where == f"line {FULL_SEXP.count(chr(10)) + 1}, column 1"


def test_sexpr_parts_not_read():
    # alternatives after a directive's first action, abort transitions and later transitions are not read
    text = FULL_SEXP.replace("(hold)", "(clear :region (pt :x 0 :y 0))").replace("(time :value 11)", "(whatever 1 2)")
    text = text.replace("(nextStep :id 3 :condition (true))", "(nextStep :id 3 :condition (unknown))")
    assert parse_sexpr(text) == parse_sexpr(FULL_SEXP)


def test_sexpr_errors_found_by_check_setplay():
    # a step never reached from the first one: named by its place in the set play
    text = FULL_SEXP.replace("(nextStep :id 2\n", "(nextStep :id 9\n")
    with pytest.raises(SetplayError, match="no step has id 9") as info:
        parse_sexpr(text, "corner.sexp")
    assert info.value.where == "steps[0].next_step" and info.value.source == "corner.sexp"


def test_sexpr_too_deep_and_too_big():
    deep = "(setplay " + "(list " * 10_000 + ")" * 10_001
    with pytest.raises(SetplayError, match="deeper than 64") as info:
        parse_sexpr(deep, "deep.sexp")
    assert info.value.where == f"line 1, column {10 + 6 * (MAX_DEPTH - 1)}"  # 64 levels: setplay + 63
    with pytest.raises(SetplayError, match="limit"):
        parse_sexpr(" " * (MAX_FILE_BYTES + 1), "big.sexp")
    with pytest.raises(SetplayError, match="no \\(setplay"):
        parse_sexpr("; only a comment\n", "empty.sexp")
    with pytest.raises(SetplayError, match="expected \\(setplay"):
        parse_sexpr("(step :id 0)", "step.sexp")
    with pytest.raises(SetplayError, match="expected \\(setplay"):
        parse_sexpr("setplay", "atom.sexp")


def test_sexpr_never_evaluates():
    # text that would run code under eval is only an unknown construct here
    with pytest.raises(SetplayError, match="expected \\(setplay"):
        parse_sexpr('(__import__ "os")')


# -- atomic writes -----------------------------------------------------------------------------------------------
def test_atomic_write_creates_folders_and_keeps_text_exact(tmp_path):
    path = tmp_path / "a" / "b" / "file.txt"
    atomic_write_text(path, "line\r\nnext\n")
    assert path.read_bytes() == b"line\r\nnext\n"
    atomic_write_bytes(path, b"\x00\x01")
    assert path.read_bytes() == b"\x00\x01"
    assert os.listdir(path.parent) == ["file.txt"]
    with pytest.raises(TypeError):
        atomic_write_text(path, b"bytes")  # type: ignore[arg-type]


@pytest.mark.parametrize("failing", ["replace", "fsync"])
def test_atomic_write_failure_keeps_old_file(tmp_path, monkeypatch, failing):
    path = tmp_path / "play.json"
    write_setplay(small_setplay(), path)
    before = path.read_bytes()

    def boom(*args, **kwargs):
        raise OSError("disk on fire")

    monkeypatch.setattr(atomic.os, failing, boom)
    with pytest.raises(OSError, match="disk on fire"):
        write_setplay(full_setplay(), path)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == ["play.json"]  # no temporary file left behind


def test_atomic_write_keeps_permissions(tmp_path):
    path = tmp_path / "f.txt"
    path.write_text("old")
    os.chmod(path, 0o640)
    atomic_write_text(path, "new")
    assert path.read_text() == "new" and (path.stat().st_mode & 0o777) == 0o640
