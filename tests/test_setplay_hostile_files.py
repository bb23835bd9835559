"""Hostile set-play files: counts and sizes taken from a file are checked against the file's own
contents before anything is built from them, strings refuse control characters, and error
messages quote only an excerpt of a huge value.

The clustering artefact (``load_clustering``, ``full_match_v0.parallel_env(control="setplay",
setplays=FILE)``), the JSON set-play reader and the FCPortugal s-expression reader are each
given what a fuzzer would send: a count of a billion, shapes that disagree with the data,
NaN and ``1e400``, deep nesting, duplicate keys, NUL bytes, megabyte strings.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from soccerzoo.cli import main
from soccerzoo.envs.full_match.setplays import files
from soccerzoo.envs.full_match.setplays.artefact import (
    FORMAT,
    SetplayClustering,
    load_clustering,
    save_clustering,
)
from soccerzoo.envs.full_match.setplays.files import (
    MAX_DEPTH,
    loads,
    loads_setplays,
    parse_sexpr,
    read_setplays,
    setplay_to_dict,
)
from soccerzoo.envs.full_match.setplays.language import (
    TRUE,
    Behaviour,
    Placement,
    Setplay,
    SetplayError,
    Step,
    check_setplay,
)
from soccerzoo.envs.full_match.setplays.organise import summary, write_figures

MESSAGE_LIMIT = 400  # characters: a message quoting an excerpt stays about this short


# -- helpers ----------------------------------------------------------------------------------------------
def play(name: str = "play", **changes) -> Setplay:
    """A valid one-step set play."""
    fields = dict(
        name=name,
        play_mode="corner",
        kind="offensive",
        ball=(14.0, 9.0),
        our_players=("taker", "receiver"),
        their_players=("keeper",),
        abort=TRUE,
        steps=(
            Step(
                0,
                0.0,
                5.0,
                (Placement("taker", 14.0, 9.0), Placement("receiver", 11.0, 5.0)),
                (Placement("keeper", 14.5, 0.0),),
                (Behaviour("taker", "pass_to", target="receiver"),),
                None,
                TRUE,
            ),
        ),
    )
    fields.update(changes)
    return Setplay(**fields)


def play_dict(**changes) -> dict:
    d = setplay_to_dict(check_setplay(play()))
    d.update(changes)
    return d


def clustering_doc() -> dict:
    """A consistent artefact of 4 set plays and 3 final clusters, every section filled.

    Level 1 splits the plays {0} | {1, 2, 3}; level 2 keeps the first whole (1 id) and splits
    the second in two (labels 0, 1, 1), so the final clusters are 0 | 1 + [0, 1, 1].
    """
    return {
        "format": FORMAT,
        "version": 1,
        "num_clusters": 3,
        "clusters": [0, 1, 2, 2],
        "level1": {
            "c_values": [2, 3],
            "silhouette": [0.5, None],
            "all_silhouettes": [[0.5, 0.4], [None, None]],
            "c_best": 2,
            "labels": [0, 1, 1, 1],
            "memberships": [[0.9, 0.1, 0.2, 0.0], [0.1, 0.9, 0.8, 1.0]],
        },
        "level2": [
            {"cluster": 0, "members": [0], "c_values": [], "silhouette": [], "c_best": 1,
             "best_silhouette": None, "labels": [0]},
            {"cluster": 1, "members": [1, 2, 3], "c_values": [2], "silhouette": [0.6], "c_best": 2,
             "best_silhouette": 0.6, "labels": [0, 1, 1]},
        ],  # fmt: skip
        "agreement": {"labels": "idea", "adjusted_rand_index": 0.5, "purity": 1.0,
                      "level1_adjusted_rand_index": -0.1, "level1_purity": 0.75, "num_labels": 2},  # fmt: skip
        "parameters": {"m": 2.0, "seed": 2**63 - 1, "n": 4, "distances": {"mirror": True, "cutoff": 10.0}},
        "setplays": [setplay_to_dict(check_setplay(play(f"play_{i}"))) for i in range(4)],
    }


SEXP_STEP = """(step :id 0 :waitTime 0.5 :abortTime 8
      :participants (list (at (playerRole :roleName taker) (pt :x 14.9 :y 9.9))
                          (at (playerRole :roleName receiver) (pt :x 11 :y 6)))
      :transitions (list (finish :condition (true)
        :directives (list (do :players (list (playerRole :roleName taker)) :actions (list (shoot)))))))"""
SEXP_PLAYERS = "(list (playerRole :roleName taker) (playerRole :roleName receiver))"
SEXP = f"(setplay :name short :players {SEXP_PLAYERS} :abortCond (bowner :team opp) :steps (seq {SEXP_STEP}))"


def sexp_with_opponents(count: int) -> str:
    """:data:`SEXP` whose :players also lists ``count`` opponent roles."""
    roles = " ".join(f"(playerRole :roleName opp{i})" for i in range(count))
    return SEXP.replace(SEXP_PLAYERS, SEXP_PLAYERS[:-1] + " " + roles + ")")


def write_doc(tmp_path: Path, doc, name: str = "clusters.json") -> Path:
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc), encoding="utf-8")
    return path


def refused(path: Path, where: str | None, *words: str) -> SetplayError:
    """``load_clustering(path)`` fails naming the file, the place (``None``: any) and ``words``,
    in a short message."""
    with pytest.raises(SetplayError) as info:
        load_clustering(path)
    err = info.value
    assert str(path) in str(err)
    assert where is None or err.where == where, str(err)
    for w in words:
        assert w in str(err), str(err)
    assert len(str(err)) < MESSAGE_LIMIT + len(str(path)), str(err)[:1000]
    return err


# the child loads the file under an address-space limit of what it has after its imports plus
# 512 MiB: building anything of a billion items fails with MemoryError instead of taking the machine
_LIMITED_CHILD = textwrap.dedent(
    """
    import resource, sys
    from soccerzoo.envs import full_match_v0
    from soccerzoo.envs.full_match.setplays.artefact import load_clustering
    from soccerzoo.envs.full_match.setplays.language import SetplayError

    def address_space():
        with open("/proc/self/status") as f:
            return next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))

    limit = address_space() + 512 * 2**20
    resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
    load = {
        "load_clustering": load_clustering,
        "parallel_env": lambda p: full_match_v0.parallel_env(control="setplay", setplays=p),
    }[sys.argv[1]]
    try:
        load(sys.argv[2])
    except SetplayError as err:
        print("refused:", err)
        sys.exit(0)
    print("accepted")
    sys.exit(1)
    """
)


def load_with_memory_limit(how: str, path: Path) -> str:
    """Run ``how`` (``load_clustering`` or ``parallel_env``) on ``path`` in a child process with
    little memory to spare; the child's output, asserting that it refused the file."""
    done = subprocess.run(
        [sys.executable, "-c", _LIMITED_CHILD, how, str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"},
    )
    assert done.returncode == 0, (done.stdout, done.stderr[-2000:])
    assert done.stdout.startswith("refused:"), done.stdout
    return done.stdout


# -- the clustering artefact: counts against the file's contents ---------------------------------------------
def test_consistent_hand_made_clustering_loads(tmp_path):
    """The reference document of these tests is accepted, so each refusal below is the change's."""
    cl = load_clustering(write_doc(tmp_path, clustering_doc()))
    assert cl.num_clusters == 3 and cl.clusters == [0, 1, 2, 2]
    assert cl.all_members() == [cl.members(c) for c in range(3)] == [[0], [1], [2, 3]]
    save_clustering(cl, tmp_path / "again.json")
    assert load_clustering(tmp_path / "again.json") == cl


@pytest.mark.skipif(sys.platform != "linux", reason="the child reads its address space from /proc")
def test_huge_num_clusters_is_refused_before_allocating(tmp_path):
    path = write_doc(tmp_path, {**clustering_doc(), "num_clusters": 1_000_000_000})
    out = load_with_memory_limit("load_clustering", path)
    assert "num_clusters is 1000000000, more than the 4 set plays" in out


@pytest.mark.skipif(sys.platform != "linux", reason="the child reads its address space from /proc")
def test_huge_num_clusters_given_to_parallel_env_is_refused_before_allocating(tmp_path):
    path = write_doc(tmp_path, {**clustering_doc(), "num_clusters": 1_000_000_000})
    out = load_with_memory_limit("parallel_env", path)
    assert str(path) in out and "num_clusters is 1000000000" in out


def test_cluster_ids_may_be_a_numpy_array_but_not_a_string():
    plays = [check_setplay(play(f"p{i}")) for i in range(3)]
    assert SetplayClustering(plays, np.array([1, 0, 1]), 2).clusters == [1, 0, 1]
    with pytest.raises(ValueError, match="clusters must be a list of cluster ids, got '010'"):
        SetplayClustering(plays, "010", 2)


def test_huge_num_clusters_built_in_python_is_refused_before_allocating():
    plays = [check_setplay(play(f"p{i}")) for i in range(3)]
    with pytest.raises(ValueError, match="num_clusters is 1000000000000, more than the 3 set plays"):
        SetplayClustering(plays, [0, 0, 0], 10**12)


def test_num_clusters_of_a_thousand_digits_is_refused(tmp_path):
    text = json.dumps(clustering_doc()).replace('"num_clusters": 3', '"num_clusters": ' + "9" * 1000)
    refused(write_doc(tmp_path, text), "num_clusters", "an integer of 1000 digits")


def test_more_cluster_labels_than_setplays_are_refused(tmp_path):
    refused(write_doc(tmp_path, {**clustering_doc(), "clusters": [0, 1, 2, 2] * 1000}), "", "4000 cluster labels for 4")


def test_level1_c_best_above_the_number_of_setplays_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["c_best"] = 10**9
    refused(write_doc(tmp_path, doc), "level1.c_best", "1..4")


def test_level1_searched_c_above_the_number_of_setplays_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["c_values"] = [2, 10**9]
    refused(write_doc(tmp_path, doc), "level1.c_values[1]", "1..4")


def test_level1_silhouettes_not_one_per_searched_c_are_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["silhouette"] = [0.5]
    refused(write_doc(tmp_path, doc), "level1.silhouette", "has 1 items, but level1.c_values has 2")


def test_level1_labels_not_one_per_setplay_are_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["labels"] = [0, 1]
    refused(write_doc(tmp_path, doc), "level1.labels", "has 2 items where 4 are needed")


def test_level1_label_outside_c_best_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["labels"][3] = 2
    refused(write_doc(tmp_path, doc), "level1.labels[3]", "0..1")


def test_memberships_with_more_rows_than_c_best_are_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["memberships"].append([0.0] * 4)
    refused(write_doc(tmp_path, doc), "level1.memberships", "3 items, more than the limit of 2")


def test_memberships_row_not_one_per_setplay_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["memberships"][1] = [1.0] * 3
    refused(write_doc(tmp_path, doc), "level1.memberships[1]", "has 3 items where 4")


def test_membership_outside_zero_one_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"]["memberships"][0][2] = 5.0
    refused(write_doc(tmp_path, doc), "level1.memberships[0][2]", "[0, 1]")


def test_memberships_without_c_best_are_refused(tmp_path):
    doc = clustering_doc()
    del doc["level1"]["c_best"]
    refused(write_doc(tmp_path, doc), "level1.memberships", "needs level1.c_best")


def test_level2_with_more_entries_than_level1_clusters_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level2"].append(doc["level2"][0])
    refused(write_doc(tmp_path, doc), "level2", "3 items, more than the limit of 2")


def test_level2_member_outside_the_setplays_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level2"][1]["members"][2] = 10**9
    refused(write_doc(tmp_path, doc), "level2[1].members[2]", "0..3")


def test_level2_member_in_two_level1_clusters_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level2"][1]["members"][0] = 0
    refused(write_doc(tmp_path, doc), "level2[1].members", "once")


def test_level2_labels_not_one_per_member_are_refused(tmp_path):
    doc = clustering_doc()
    doc["level2"][1]["labels"] = [0, 1]
    refused(write_doc(tmp_path, doc), "level2[1].labels", "has 2 items where 3")


def test_level2_labels_disagreeing_with_the_clusters_are_refused(tmp_path):
    doc = clustering_doc()
    doc["level2"][1]["labels"] = [1, 0, 1]
    refused(write_doc(tmp_path, doc), "level2[1].labels", "set play 1 is in cluster 1")


def test_level2_c_best_not_summing_to_num_clusters_is_refused(tmp_path):
    doc = clustering_doc()
    doc["level2"][1]["c_best"] = 3
    refused(write_doc(tmp_path, doc), "level2", "sum to 4, not num_clusters = 3")


def test_parameters_n_other_than_the_number_of_setplays_is_refused(tmp_path):
    doc = clustering_doc()
    doc["parameters"]["n"] = 10**9
    refused(write_doc(tmp_path, doc), "parameters.n", "holds 4 set plays")


def test_agreement_num_labels_above_the_number_of_setplays_is_refused(tmp_path):
    doc = clustering_doc()
    doc["agreement"]["num_labels"] = 10**9
    refused(write_doc(tmp_path, doc), "agreement.num_labels", "1..4")


def test_figures_of_a_clustering_without_level1_results_are_refused(tmp_path):
    doc = clustering_doc()
    doc["level1"] = {"c_best": 2}
    cl = load_clustering(write_doc(tmp_path, doc))
    for make in (summary, lambda c: write_figures(c, tmp_path / "figures")):
        with pytest.raises(ValueError, match="the clustering has no level-1 c_values, silhouette, labels"):
            make(cl)
    assert not (tmp_path / "figures").exists()


def test_figures_of_a_clustering_whose_silhouettes_are_all_null_are_drawn(tmp_path):
    doc = clustering_doc()
    doc["level1"]["silhouette"] = [None, None]
    cl = load_clustering(write_doc(tmp_path, doc))
    assert "fuzzy silhouette n/a" in summary(cl)
    written = write_figures(cl, tmp_path / "figures")
    assert (tmp_path / "figures" / "figure4b_level1_sizes.csv").read_text().splitlines()[1:] == ["1,1", "2,3"]
    assert len(written) >= 4


# -- the clustering artefact: JSON a fuzzer sends -------------------------------------------------------------
def test_deeply_nested_clustering_is_refused_cleanly(tmp_path):
    text = json.dumps(clustering_doc()).replace('"m": 2.0', '"m": ' + "[" * 100_000 + "]" * 100_000)
    # the list opens at depth 3 (the document, its parameters): the 63rd "[" is level 65
    err = refused(write_doc(tmp_path, text), f"line 1, column {text.index('[[[') + MAX_DEPTH - 1}", "deeper than 64")
    assert "RecursionError" not in str(err)


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e400"])
def test_non_finite_silhouette_is_refused(tmp_path, literal):
    text = json.dumps(clustering_doc()).replace('"silhouette": [0.5, null]', f'"silhouette": [{literal}, null]')
    refused(write_doc(tmp_path, text), "level1.silhouette[0]", "number")


def test_non_finite_parameter_is_refused(tmp_path):
    text = json.dumps(clustering_doc()).replace('"cutoff": 10.0', '"cutoff": 1e400')
    refused(write_doc(tmp_path, text), "parameters.distances.cutoff", "finite")


def test_duplicate_key_in_clustering_is_refused(tmp_path):
    text = json.dumps(clustering_doc()).replace('"num_clusters": 3', '"num_clusters": 3, "num_clusters": 3')
    refused(write_doc(tmp_path, text), "num_clusters", "given twice")


def test_duplicate_key_in_parameters_is_refused(tmp_path):
    text = json.dumps(clustering_doc()).replace('"m": 2.0', '"m": 2.0, "m": 3.0')
    refused(write_doc(tmp_path, text), "parameters.m", "given twice")


def test_unknown_key_in_clustering_is_refused(tmp_path):
    refused(write_doc(tmp_path, {**clustering_doc(), "num_cluster": 3}), "num_cluster", "unknown key")


def test_many_empty_objects_in_clustering_are_refused(tmp_path, monkeypatch):
    """``[{}, {}, ...]`` takes some 30 times its size once parsed: a file holds at most one
    object or list per 8 bytes of its size limit (checked here under a 64 KiB limit)."""
    monkeypatch.setattr("soccerzoo.envs.full_match.setplays.artefact.MAX_BYTES", 64 * 1024)
    text = json.dumps({**clustering_doc(), "setplays": []}).replace('"m": 2.0', '"m": [' + "{}," * 20_000 + "{}]")
    err = refused(write_doc(tmp_path, text), None, "more than 8192 objects and lists")
    assert err.where.startswith("line 1, column ")


def test_control_character_in_clustering_label_is_refused(tmp_path):
    doc = clustering_doc()
    doc["agreement"]["labels"] = "idea\x00"
    refused(write_doc(tmp_path, doc), "agreement.labels", "control character (U+0000)")


def test_control_character_in_parameter_key_is_refused(tmp_path):
    doc = clustering_doc()
    doc["parameters"]["bad\x1bkey"] = 1
    refused(write_doc(tmp_path, doc), "parameters (a key)", "control character (U+001B)")


def test_clustering_path_that_is_not_a_path_is_a_type_error():
    with pytest.raises(TypeError, match="a clustering file is a path"):
        load_clustering(5)


def test_clustering_error_quotes_an_excerpt_of_a_huge_label():
    plays = [check_setplay(play(f"p{i}")) for i in range(3)]
    with pytest.raises(ValueError) as info:
        SetplayClustering(plays, [0, 0, "x" * 10_000_000], 1)
    assert "clusters[2] = 'xxx" in str(info.value) and len(str(info.value)) < MESSAGE_LIMIT


# -- set-play strings: no control characters ------------------------------------------------------------------
def test_nul_in_setplay_name_is_refused():
    with pytest.raises(SetplayError, match=r"name: holds a control character \(U\+0000\) at position 3"):
        loads(json.dumps(play_dict(name="abc\x00def")))


@pytest.mark.parametrize("char", ["\x00", "\x07", "\n", "\x1b", "\x7f", "\x85", "\u2028"])
@pytest.mark.parametrize("key", ["name", "idea", "author"])
def test_control_character_in_setplay_text_is_refused(key, char):
    with pytest.raises(SetplayError, match=f"{key}: holds a control character"):
        loads(json.dumps(play_dict(**{key: f"a{char}b"})))


def test_comment_may_hold_line_breaks_but_not_nul():
    assert loads(json.dumps(play_dict(comment="one\ntwo\r\n\tthree"))).comment == "one\ntwo\r\n\tthree"
    with pytest.raises(SetplayError, match=r"comment: holds a control character \(U\+0000\)"):
        loads(json.dumps(play_dict(comment="one\x00two")))


def test_role_with_a_trailing_newline_is_refused():
    """``$`` matches before a final newline: the role pattern must hold over the whole string."""
    d = play_dict()
    d["our_players"][0] = "taker\n"
    d["steps"][0]["ours"][0]["role"] = "taker\n"
    with pytest.raises(SetplayError, match="our_players"):
        loads(json.dumps(d))


def test_nul_in_role_is_refused():
    d = play_dict()
    d["their_players"] = ["keeper\x00"]
    d["steps"][0]["theirs"][0]["role"] = "keeper\x00"
    with pytest.raises(SetplayError, match=r"their_players\[0\]: holds a control character"):
        loads(json.dumps(d))


def test_nul_in_zone_is_refused():
    d = play_dict()
    d["abort"] = {"op": "ball_in", "region": {"zone": "field\x00"}}
    with pytest.raises(SetplayError, match=r"abort.region.zone: holds a control character"):
        loads(json.dumps(d))


def test_nul_in_setplay_built_in_python_is_refused():
    with pytest.raises(SetplayError, match="name: holds a control character"):
        check_setplay(play("abc\x00"))


def test_nul_in_sexp_setplay_name_is_refused():
    text = SEXP.replace(":name short", ':name "short\x00corner"')
    with pytest.raises(SetplayError, match=r"name: holds a control character \(U\+0000\)"):
        parse_sexpr(text)


# -- error messages quote an excerpt ------------------------------------------------------------------------
def test_error_quotes_an_excerpt_of_a_huge_value():
    with pytest.raises(SetplayError) as info:
        check_setplay(play(kind="k" * 8_000_000))
    message = str(info.value)
    assert message.startswith("kind: must be one of") and "(8000002 characters)" in message
    assert len(message) < MESSAGE_LIMIT


def test_sexp_error_quotes_an_excerpt_of_a_huge_zone():
    text = SEXP.replace("(bowner :team opp)", "(bpos :region (zone :name " + "z" * 4000 + "))")
    with pytest.raises(SetplayError, match="unknown zone 'zzz") as info:
        parse_sexpr(text)
    assert len(str(info.value)) < MESSAGE_LIMIT + 200  # the known zones are listed too


def test_json_error_quotes_an_excerpt_of_a_huge_string():
    d = play_dict()
    d["steps"][0]["wait_time"] = "w" * 1_000_000
    with pytest.raises(SetplayError, match="steps\\[0\\].wait_time: must be a number, got the string 'www") as info:
        loads(json.dumps(d))
    assert len(str(info.value)) < MESSAGE_LIMIT


# -- the s-expression reader: lists bounded while reading ------------------------------------------------
def test_sexp_reference_text_is_valid():
    assert parse_sexpr(SEXP).name == "short"


def test_sexp_with_a_hundred_thousand_roles_is_refused_by_its_list_limit():
    """Looking each role up in the roles seen so far took 256 s for 100 000 of them."""
    text = sexp_with_opponents(100_000)
    with pytest.raises(SetplayError, match="of players has 100002 items, more than the limit of 256"):
        parse_sexpr(text)


def test_sexp_with_twelve_opponent_roles_is_refused_while_reading():
    text = sexp_with_opponents(12)
    with pytest.raises(SetplayError, match="more than 11 of their roles: 'opp11' is one too many"):
        parse_sexpr(text)


def test_sexp_with_more_steps_than_the_limit_is_refused_before_they_are_read():
    text = SEXP.replace(SEXP_STEP, " ".join([SEXP_STEP] * 33))
    with pytest.raises(SetplayError, match="of steps has 33 items, more than the limit of 32"):
        parse_sexpr(text)


def test_sexp_and_with_too_many_operands_is_refused():
    text = SEXP.replace("(bowner :team opp)", "(and " + "(true) " * 300 + ")")
    with pytest.raises(SetplayError, match=r"\(and ...\) has 300 operands, more than the limit of 256"):
        parse_sexpr(text)


# -- JSON set-play files: objects bounded by the size limit --------------------------------------------------
def test_many_empty_objects_in_a_library_are_refused():
    text = '{"format": "soccerzoo-setplay-library", "version": 1, "setplays": [' + "{}," * 600_000 + "{}]}"
    with pytest.raises(SetplayError, match="more than 524288 objects and lists"):
        loads_setplays(text)


# -- paths and folders ------------------------------------------------------------------------------------
@pytest.mark.parametrize("read", [load_clustering, read_setplays], ids=["clustering", "setplays"])
def test_path_with_a_nul_is_named_by_an_excerpt(read):
    with pytest.raises(SetplayError, match=r"^'plays\\x00.json': not a usable path"):
        read("plays\x00.json")


@pytest.mark.parametrize("read", [load_clustering, read_setplays], ids=["clustering", "setplays"])
def test_overlong_path_is_a_setplay_error_quoting_an_excerpt(read):
    with pytest.raises(SetplayError, match="cannot read") as info:
        read("p" * 100_000 + ".json")
    assert "ppp...ppp" in str(info.value) and len(str(info.value)) < MESSAGE_LIMIT


def test_folder_of_more_files_than_max_setplays_is_refused_before_reading(tmp_path, monkeypatch):
    monkeypatch.setattr(files, "MAX_SETPLAYS", 3)
    for i in range(4):
        (tmp_path / f"{i}.json").write_text("not JSON")  # never read: the count refuses first
    with pytest.raises(SetplayError, match="holds 4 set-play files, more than the limit of 3"):
        read_setplays(tmp_path)


def test_check_command_on_an_overlong_path_reports_it(capsys):
    assert main(["setplays", "check", "p" * 100_000]) == 1
    out = capsys.readouterr().out
    assert "cannot read" in out and len(out) < MESSAGE_LIMIT


def test_a_clustering_s_repr_is_short_so_error_messages_stay_short():
    import gymnasium

    import soccerzoo.envs  # noqa: F401  (registers the Gymnasium ids)

    clustering = load_clustering(None)
    assert repr(clustering) == f"SetplayClustering({len(clustering.setplays)} set plays in {clustering.num_clusters} clusters)"
    with pytest.raises(TypeError) as err:
        gymnasium.make("soccerzoo/SetplaySelection-v0", setplays=clustering, bogus=1)
    assert len(str(err.value)) < 2000
