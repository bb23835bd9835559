"""The published JSON Schemas: set plays (``setplay.schema.json``) and leaderboard results
(``result.schema.json``). Each file equals what SoccerZoo generates; every shipped or generated
file validates with the plain ``jsonschema`` package (nothing of SoccerZoo in the validation
call); SoccerZoo's readers accept and refuse what the schema does, naming the file and the place."""

from __future__ import annotations

import copy
import json
import random
from pathlib import Path

import jsonschema
import pytest

from soccerzoo.envs.full_match.setplays import files
from soccerzoo.envs.full_match.setplays.artefact import DEFAULT_CLUSTERING
from soccerzoo.envs.full_match.setplays.files import SCHEMA, SCHEMA_PATH, setplay_from_dict, setplay_to_dict
from soccerzoo.envs.full_match.setplays.generator import generate_demonstrations
from soccerzoo.envs.full_match.setplays.language import (
    AREAS,
    HORIZONTAL_ZONES,
    VERTICAL_ZONES,
    Region,
    SetplayError,
)

REPO = Path(__file__).resolve().parents[1]


def plain_validator(path: Path) -> jsonschema.Draft202012Validator:
    """A validator of the schema file as an outside user builds it: json and jsonschema only."""
    schema = json.loads(path.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def first_error(validator: jsonschema.Draft202012Validator, value) -> tuple[tuple, str] | None:
    """``(path, keyword)`` of jsonschema's first error, as :func:`files.schema_error` gives it."""
    err = next(iter(validator.iter_errors(value)), None)
    return None if err is None else (tuple(err.absolute_path), err.validator)


# -- set plays: the file is the generated schema ------------------------------------------------------------
def test_setplay_schema_file_is_the_generated_schema():
    assert SCHEMA_PATH.read_text(encoding="utf-8") == files.schema_text(), (
        "rerun: python -m soccerzoo.envs.full_match.setplays.files --write-schema"
    )


def test_setplay_zones_are_what_the_language_names():
    names = files.zone_names()
    assert len(names) == len(set(names)) == 1 + len(AREAS) + 12 + 2 * 36
    for name in names:
        assert Region.named(name).zone == name
    parts = ["field", *AREAS, *HORIZONTAL_ZONES, *VERTICAL_ZONES, "left_wing"]
    others = [*parts, *(f"{a}/{b}" for a in parts for b in parts)]
    for name in others:
        if name not in names:
            with pytest.raises(SetplayError):
                Region.named(name)


# -- set plays: every shipped and generated play validates with plain jsonschema ------------------------------
def test_every_shipped_setplay_validates_against_the_shipped_schema():
    validator = plain_validator(SCHEMA_PATH)
    shipped = json.loads(DEFAULT_CLUSTERING.read_text(encoding="utf-8"))["setplays"]
    assert len(shipped) == 382
    errors = [(i, next(validator.iter_errors(play), None)) for i, play in enumerate(shipped)]
    bad = [(i, e.message[:200]) for i, e in errors if e is not None]
    assert not bad, bad[:5]
    assert any(c.get("region", {}).get("zone") in AREAS for play in shipped for c in _conditions(play))


def _conditions(play: dict):
    stack = [play["abort"], *(s["condition"] for s in play["steps"])]
    while stack:
        c = stack.pop()
        yield c
        stack.extend(c.get("children", ()))


def test_generated_setplays_validate_against_the_shipped_schema():
    validator = plain_validator(SCHEMA_PATH)
    for sp in generate_demonstrations(n=60, seed=7):
        d = setplay_to_dict(sp)
        assert first_error(validator, d) is None, sp.name
        assert files.schema_error(d) is None


def test_docstring_example_and_written_files_validate(tmp_path):
    validator = plain_validator(SCHEMA_PATH)
    text = files.__doc__.split("A complete example, two steps of a short corner::\n", 1)[1]
    block = text.split("\n\n", 1)[0]
    assert validator.is_valid(json.loads(block))
    sp = files.loads(block)
    files.write_setplay(sp, tmp_path / "p.json")
    assert validator.is_valid(json.loads((tmp_path / "p.json").read_text()))


# -- set plays: the reader refuses what the schema refuses, at the same place --------------------------------
def _small() -> dict:
    text = files.__doc__.split("A complete example, two steps of a short corner::\n", 1)[1].split("\n\n", 1)[0]
    return json.loads(text)


BAD_CASES = {
    "zone unknown": lambda d: d["steps"][1]["condition"]["children"][1]["children"][0]["region"].update(zone="moon"),
    "zone area": None,  # valid: a fixed area (the 60 shipped plays the old schema refused)
    "zone with box": None,
    "action unknown": lambda d: d["steps"][0]["behaviours"][0].update(action="kick"),
    "op unknown": lambda d: d.update(abort={"op": "ball_near"}),
    "op not a string": lambda d: d.update(abort={"op": 3}),
    "leaf extra field": lambda d: d.update(abort={"op": "true", "region": {"zone": "field"}}),
    "leaf missing field": lambda d: d.update(abort={"op": "player_in", "role": "taker"}),
    "not two children": lambda d: d.update(abort={"op": "not", "children": [{"op": "true"}, {"op": "true"}]}),
    "or one child": lambda d: d.update(abort={"op": "or", "children": [{"op": "true"}]}),
    "pass_to both": lambda d: d["steps"][0]["behaviours"][0].update(point=[1, 2]),
    "pass_to neither": lambda d: d["steps"][0]["behaviours"][0].pop("target"),
    "move_to no point": lambda d: d["steps"][0]["behaviours"][1].pop("point"),
    "shoot with point": lambda d: d["steps"][1]["behaviours"][0].update(point=[1, 2]),
    "role reserved": lambda d: d["our_players"].__setitem__(0, "us"),
    "role pattern": lambda d: d["our_players"].__setitem__(0, "9lives"),
    "role newline": lambda d: d["our_players"].__setitem__(0, "taker\n"),
    "role twice": lambda d: d["our_players"].append("taker"),
    "name empty": lambda d: d.update(name=""),
    "name control": lambda d: d.update(name="a\x1bb"),
    "name newline": lambda d: d.update(name="name\n"),
    "comment tab": None,
    "comment nul": lambda d: d.update(comment="a\x00b"),
    "ball three": lambda d: d.update(ball=[1, 2, 3]),
    "ball one": lambda d: d.update(ball=[1]),
    "ball string": lambda d: d.update(ball="centre"),
    "ball far": lambda d: d.update(ball=[16.5, 0]),
    "ball bool": lambda d: d.update(ball=[True, 0]),
    "box three": lambda d: d["steps"][1]["condition"]["children"][0]["region"].update(box=[1, 2, 3]),
    "region empty": lambda d: d.update(abort={"op": "ball_in", "region": {}}),
    "id float": lambda d: d["steps"][0].update(id=0.5),
    "id integral float": None,
    "id big": lambda d: d["steps"][0].update(id=10_000),
    "next_step string": lambda d: d["steps"][0].update(next_step="1"),
    "next_step negative": lambda d: d["steps"][0].update(next_step=-1),
    "wait_time null": lambda d: d["steps"][0].update(wait_time=None),
    "time too long": lambda d: d["steps"][0].update(abort_time=601),
    "version 2": lambda d: d.update(version=2),
    "version true": lambda d: d.update(version=True),
    "version 1.0": None,
    "format": lambda d: d.update(format="soccerzoo-setplays"),
    "unknown key": lambda d: d.update(notes="x"),
    "step unknown key": lambda d: d["steps"][0].update(colour="red"),
    "missing kind": lambda d: d.pop("kind"),
    "missing ours": lambda d: d["steps"][1].pop("ours"),
    "steps empty": lambda d: d.update(steps=[]),
    "steps object": lambda d: d.update(steps={"0": {}}),
    "too many steps": lambda d: d["steps"].extend([d["steps"][1]] * 40),
    "too many players": lambda d: d["our_players"].extend(f"p{i}" for i in range(11)),
    "invertible 1": lambda d: d.update(invertible=1),
    "kind sideways": lambda d: d.update(kind="sideways"),
    "play mode": lambda d: d.update(play_mode="penalty"),
    "time_after negative": lambda d: d.update(abort={"op": "time_after", "value": -1}),
    "mode unknown": lambda d: d.update(abort={"op": "play_mode", "mode": "penalty"}),
}


def _apply(name: str) -> dict:
    d = _small()
    edit = BAD_CASES[name]
    if name == "zone area":
        d["abort"] = {"op": "ball_in", "region": {"zone": "their_area"}}
    elif name == "zone with box":
        d["abort"] = {"op": "ball_in", "region": {"zone": "their_back", "box": [10, 16, -11, 11]}}
    elif name == "comment tab":
        d["comment"] = "a\tb\nc"
    elif name == "id integral float":
        d["steps"][1]["id"] = 1.0
    elif name == "version 1.0":
        d["version"] = 1.0
    else:
        edit(d)
    return d


@pytest.mark.parametrize("name", list(BAD_CASES))
def test_reader_and_plain_jsonschema_agree(tmp_path, name):
    validator = plain_validator(SCHEMA_PATH)
    d = _apply(name)
    expected = first_error(validator, d)
    assert files.schema_error(d) == expected
    path = tmp_path / "play.json"
    path.write_text(json.dumps(d), encoding="utf-8")
    if expected is None:
        if BAD_CASES[name] is None:  # valid by design: the reader reads it
            files.read_setplay(path)
        return
    with pytest.raises(SetplayError) as info:
        files.read_setplay(path)
    err = info.value
    assert err.source == str(path) and str(path) in str(err)
    where = files._where(expected[0])
    if expected[1] == "additionalProperties":  # the reader names the unknown key itself
        assert err.where.startswith(where) and err.where != where
    else:
        assert err.where == where, str(err)


def _mutants(seed: int, count: int):
    """Random small breakages of valid set plays: keys dropped or added, values swapped for
    values of other types and sizes, lists grown and emptied."""
    rng = random.Random(seed)
    bases = [setplay_to_dict(sp) for sp in generate_demonstrations(n=20, seed=3)] + [_small()]
    odd = [None, True, 0, -1, 1.5, 1e6, "", "x", "us", "field", "\x00", [], [1, 2], {}, {"op": "true"}, 10**25]

    def places(value, out):
        if isinstance(value, dict):
            for k, v in value.items():
                out.append((value, k))
                places(v, out)
        elif isinstance(value, list):
            for i, v in enumerate(value):
                out.append((value, i))
                places(v, out)
        return out

    for _ in range(count):
        d = copy.deepcopy(rng.choice(bases))
        for _ in range(rng.randint(1, 2)):
            container, key = rng.choice(places(d, []))
            move = rng.random()
            if move < 0.5:
                container[key] = copy.deepcopy(rng.choice(odd))
            elif move < 0.65 and isinstance(container, dict):
                del container[key]
            elif move < 0.8 and isinstance(container, dict):
                container[rng.choice(["extra", "zone", "box", "target", "point", "children", "op"])] = rng.choice(odd)
            elif isinstance(container[key], list):
                container[key] = container[key] * rng.choice([0, 2, 40])
            elif isinstance(container[key], str):
                container[key] = rng.choice([container[key] * 70, container[key].upper(), container[key] + "\n"])
        yield d


def test_reader_and_plain_jsonschema_agree_on_random_breakages():
    """Several hundred broken plays: the reader's structural check finds the first error jsonschema
    finds (the same place and keyword), and a play jsonschema accepts passes it."""
    validator = plain_validator(SCHEMA_PATH)
    refused = 0
    for d in _mutants(seed=0, count=400):
        try:
            plain = files._plain_json("", d)
        except SetplayError:
            continue  # a huge integer: refused by the JSON reader before the schema
        expected = first_error(validator, plain)
        assert files.schema_error(plain) == expected, json.dumps(plain)[:500]
        if expected is not None:
            refused += 1
            with pytest.raises(SetplayError):
                setplay_from_dict(plain)
    assert refused > 250


def test_library_entries_follow_the_schema_without_the_header():
    entry = {k: v for k, v in _small().items() if k not in ("format", "version")}
    schema = {**SCHEMA, "required": [r for r in SCHEMA["required"] if r not in ("format", "version")]}
    validator = jsonschema.Draft202012Validator(schema)
    assert first_error(validator, entry) is None and files.schema_error(entry, entry=True) is None
    entry["kind"] = "sideways"
    assert files.schema_error(entry, entry=True) == first_error(validator, entry) == (("kind",), "enum")
    text = json.dumps({"format": "soccerzoo-setplay-library", "version": 1, "setplays": [_small(), entry]})
    with pytest.raises(SetplayError, match=r"setplays\[1\].kind: must be one of"):
        files.loads_setplays(text)


def test_schema_compiler_refuses_keywords_it_does_not_implement():
    with pytest.raises(ValueError, match="does not implement 'format'"):
        files._Compiler({}).compile({"type": "string", "format": "email"})
    with pytest.raises(ValueError, match="additionalProperties"):
        files._Compiler({}).compile({"additionalProperties": {"type": "string"}})


# -- leaderboard results ------------------------------------------------------------------------------------
from soccerzoo.leaderboards import results  # noqa: E402
from soccerzoo.leaderboards.results import ResultError, load_result, validate_result  # noqa: E402

RESULT_FILES = sorted((REPO / "leaderboards").glob("**/results/**/*.json"))
GOOD_RESULT = REPO / "leaderboards" / "results" / "corner_kick-macro" / "scripted" / "seed0.json"


def test_result_schema_file_is_the_generated_schema():
    assert results.SCHEMA_PATH.read_text(encoding="utf-8") == results.schema_text(), (
        "rerun: python -m soccerzoo.leaderboards.results --write-schema"
    )
    assert results.SCHEMA_PATH.name == "result.schema.json" and results.SCHEMA_PATH.parent.name == "leaderboards"


def test_every_committed_result_file_validates_with_plain_jsonschema():
    validator = plain_validator(results.SCHEMA_PATH)
    assert len(RESULT_FILES) >= 37 and GOOD_RESULT in RESULT_FILES  # the committed smoke board's runs
    for path in RESULT_FILES:
        data = json.loads(path.read_text(encoding="utf-8"))
        errors = [e.message[:200] for e in validator.iter_errors(data)]
        assert not errors, (path, errors[:3])
        load_result(path)  # and SoccerZoo's reader, consistency included


RESULT_CASES = {
    "metrics missing": (lambda d: d.pop("metrics"), "metrics", "missing"),
    "metric missing": (lambda d: d["metrics"].pop("score"), "metrics.score", "missing"),
    "unknown field": (lambda d: d.update(extra=1), "extra", "unknown field"),
    "seed bool": (lambda d: d.update(seed=True), "seed", "must be int, got bool"),
    "seed negative": (lambda d: d.update(seed=-1), "seed", "within 0..9223372036854775807"),
    "method newline": (lambda d: d.update(method="abc\n"), "method", "is not a method name"),
    "method spaces": (lambda d: d.update(method="Sac Plus"), "method", "is not a method name"),
    "metric name": (lambda d: d["metrics"].update({"Bad-Name": 1.0}), "metrics", "is not a metric name"),
    "metric string": (lambda d: d["metrics"].update(return_min="x"), "metrics.return_min", "int or float or None"),
    "success rate": (lambda d: d["metrics"].update(success_rate=1.5), "metrics.success_rate", "within [0, 1]"),
    "team goal rate": (lambda d: d["metrics"].update(team_goal_rate=-0.1), "metrics.team_goal_rate", "within [0, 1]"),
    "track": (lambda d: d.update(track="vsss/keeper"), "track", "unknown track"),
    "suite": (lambda d: d.update(suite="huge"), "suite", "must be one of"),
    "version": (lambda d: d.update(version=2), "version", "reads version 1"),
    "protocol field": (lambda d: d["protocol"].update(seeds=[1]), "protocol.seeds", "unknown field"),
    "protocol episodes": (lambda d: d["protocol"].update(episodes=0), "protocol.episodes", "at least 1"),
    "curve step": (
        lambda d: d["learning_curve"].append({"step": "0", "return_mean": 0.0}),
        "learning_curve[0].step",
        "must be int or float",
    ),
    "heatmap negative": (lambda d: d.update(ball_heatmap=[[0.5, -0.5]]), "ball_heatmap[0][1]", "at least 0"),
    "returns strings": (lambda d: d["episode_returns"].__setitem__(0, "1"), "episode_returns[0]", "must be"),
    "wall time": (lambda d: d.update(wall_time_s=-1.0), "wall_time_s", "at least 0"),
    "commit": (lambda d: d.update(commit=7), "commit", "must be str or None"),
}


@pytest.mark.parametrize("name", list(RESULT_CASES))
def test_result_structural_errors_name_the_file_and_the_place(tmp_path, name):
    edit, where, words = RESULT_CASES[name]
    data = json.loads(GOOD_RESULT.read_text(encoding="utf-8"))
    edit(data)
    assert not plain_validator(results.SCHEMA_PATH).is_valid(data)  # plain jsonschema refuses it too
    path = tmp_path / "seed0.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    with pytest.raises(ResultError) as info:
        load_result(path)
    assert str(info.value).startswith(f"{path}: {where}: "), str(info.value)
    assert words in str(info.value), str(info.value)


def test_result_consistency_is_checked_in_code_past_the_schema():
    """What a schema cannot say: the schema accepts these, SoccerZoo's reader refuses them."""
    validator = plain_validator(results.SCHEMA_PATH)
    good = json.loads(GOOD_RESULT.read_text(encoding="utf-8"))
    for edit, field in (
        (lambda d: d["metrics"].update(return_mean=d["metrics"]["return_mean"] + 1), "metrics.return_mean"),
        (lambda d: d["episode_returns"].append(0.0), "episode_returns"),
        (lambda d: d["protocol"].update(env="vsss"), "protocol.env"),
        (lambda d: d.update(method="dqn"), "method"),
        (lambda d: d.update(ball_heatmap=[[0.5], [0.25, 0.25]]), "ball_heatmap"),
    ):
        data = copy.deepcopy(good)
        edit(data)
        assert validator.is_valid(data)
        with pytest.raises(ResultError, match=f": {field}"):
            validate_result(data, "x.json")


def test_result_integers_with_a_zero_fraction_read_as_integers():
    data = json.loads(GOOD_RESULT.read_text(encoding="utf-8"))
    data["seed"], data["protocol"]["episodes"] = 0.0, float(data["protocol"]["episodes"])
    assert plain_validator(results.SCHEMA_PATH).is_valid(data)
    out = validate_result(data)
    assert type(out["seed"]) is int and type(out["protocol"]["episodes"]) is int
