"""Set-play files: a JSON format to write and read by hand, and a reader of FCPortugal's s-expressions.

JSON files
----------
A file ``*.json`` holds one set play (:class:`~.language.Setplay`), written in the team's
frame: metres, the team attacking ``+x``, ``y`` to its left, the league's 30 m x 20 m pitch
centred on ``(0, 0)`` (so their goal is at ``x = 15`` and the corners at ``y = +-10``).
A complete example, two steps of a short corner::

    {
      "format": "soccerzoo-setplay",
      "version": 1,
      "name": "short_corner",
      "play_mode": "corner",
      "kind": "offensive",
      "ball": [14.9, 9.9],
      "invertible": true,
      "idea": "short_corner",
      "author": "me",
      "comment": "the taker plays it short, the receiver shoots",
      "our_players": ["taker", "receiver"],
      "their_players": ["keeper"],
      "abort": {"op": "ball_owner", "target": "them"},
      "steps": [
        {
          "id": 0, "wait_time": 0.5, "abort_time": 8.0,
          "ours": [{"role": "taker", "x": 14.9, "y": 9.9}, {"role": "receiver", "x": 11.0, "y": 6.0}],
          "theirs": [{"role": "keeper", "x": 14.5, "y": 0.0}],
          "behaviours": [
            {"role": "taker", "action": "pass_to", "target": "receiver"},
            {"role": "receiver", "action": "move_to", "point": [11.0, 5.0]}
          ],
          "next_step": 1,
          "condition": {"op": "ball_owner", "target": "receiver"}
        },
        {
          "id": 1, "wait_time": 0, "abort_time": 5,
          "ours": [{"role": "receiver", "x": 11.0, "y": 5.0}],
          "behaviours": [{"role": "receiver", "action": "shoot"}],
          "next_step": null,
          "condition": {"op": "or", "children": [
            {"op": "ball_in", "region": {"box": [14.0, 16.0, -1.1, 1.1]}},
            {"op": "not", "children": [{"op": "ball_in", "region": {"zone": "their_back"}}]}
          ]}
        }
      ]
    }

The keys of a set play (any other key is an error):

* ``format`` (``"soccerzoo-setplay"``) and ``version`` (``1``): required.
* ``name``: required, 1 to 64 characters.
* ``play_mode``: required, one of ``kick_off``, ``kick_in``, ``corner``, ``goal_kick``,
  ``free_kick``, ``play_on`` (the restart the play starts from).
* ``kind``: required, ``"offensive"`` or ``"defensive"``.
* ``ball``: required, ``[x, y]``, where the ball was in the demonstrated scene.
* ``our_players``: required, 1 to 11 role names (letters, digits and ``_``, not starting with
  a digit, at most 32 characters; ``us`` and ``them`` are reserved).
* ``their_players``: the opponents' role names, default ``[]``.
* ``abort``: a condition that aborts the whole play when it holds, default
  ``{"op": "false"}`` (never aborts by condition; steps still abort on their ``abort_time``).
* ``invertible``: may be mirrored for a ball on the other side, default ``true``.
* ``idea``, ``author`` (at most 64 characters), ``comment`` (at most 4096): default ``""``.
* ``steps``: required, 1 to 32 steps; the first is where the play starts, and ``next_step``
  must chain every step once, without cycles, to one that finishes.

The keys of a step: ``id`` (required, an integer 0 to 9999), ``wait_time`` and ``abort_time``
(required, seconds, 0 to 600; the behaviours start ``wait_time`` after the step began; after
``abort_time`` the play fails: 0 means no limit, any other value must be at least
``wait_time``), ``ours`` (required, at least one
placement ``{"role", "x", "y"}`` of our players), ``theirs`` (the opponents' expected
placements, default ``[]``), ``behaviours`` (required, may be ``[]``: at most one per
placed player of ours), ``next_step`` (the id of the next step, or ``null`` to finish the
play, a success; default ``null``), ``condition`` (moves on when it holds, default
``{"op": "true"}``).

A behaviour is ``{"role": R, "action": A}`` plus the action's argument:
``move_to`` and ``dribble`` take ``"point": [x, y]``; ``pass_to`` takes either
``"target": ROLE`` (another of our roles) or ``"point": [x, y]``; ``mark`` takes
``"target": ROLE`` (one of their roles); ``shoot``, ``hold``, ``intercept`` and ``wait``
take nothing.

A condition is ``{"op": "and" | "or", "children": [two or more conditions]}``,
``{"op": "not", "children": [one condition]}``, or a leaf with exactly its fields:
``{"op": "true"}``, ``{"op": "false"}``, ``{"op": "ball_in", "region": REGION}``,
``{"op": "ball_owner", "target": "us" | "them" | OUR_ROLE}``,
``{"op": "player_in", "role": ROLE, "region": REGION}`` (a role of either team),
``{"op": "can_shoot", "role": OUR_ROLE}``,
``{"op": "can_pass", "role": OUR_ROLE, "target": OUR_ROLE}``,
``{"op": "time_after", "value": SECONDS}`` (since the step began),
``{"op": "play_mode", "mode": PLAY_MODE}``. At most 16 levels deep and 256 nodes in all.

A region is ``{"zone": Z}``, a named region (``"field"``; a fixed area of
:data:`~.language.AREAS`: ``our_area``, ``their_area`` (the penalty areas), ``our_goal_mouth``,
``their_goal_mouth``, ``our_half``, ``their_half``; or one of BahiaRT's bands: a horizontal band
``our_back``, ``our_middle``, ``our_front``, ``their_front``, ``their_middle``,
``their_back``, a vertical band ``far_right``, ``middle_right``, ``center_right``,
``center_left``, ``middle_left``, ``far_left``, or a horizontal and a vertical band joined
by ``/``: ``"their_back/center_left"``), or ``{"box": [x_min, x_max, y_min, y_max]}``. The
writer writes a named region as ``{"zone": Z}``; only a named region whose box is not
exactly the zone's (a mirrored one, off by rounding) is written with both keys, which reads
back as that box labelled with the zone.

Numbers may be written as integers where decimals are wanted (``5`` reads as ``5.0``), and
integers with a zero fraction (a step id ``1.0`` is ``1``, as JSON Schema counts it);
``true``/``false`` are never numbers; ``NaN`` and ``Infinity`` are rejected. The writer
prints floats in Python's shortest round-tripping form, so reading a written set play gives
back an equal one. Lines of the written file are at most about 100 characters, keys in
the order shown above, two-space indents, UTF-8, ending with a newline.

A *library* file holds several set plays::

    {"format": "soccerzoo-setplay-library", "version": 1, "setplays": [{...}, {...}]}

each entry a set play as above, with or without its own ``format`` and ``version`` keys.
:func:`read_setplays` reads a one-set-play file, a library, an ``.sexp`` file, or a folder
(every ``*.json`` and ``*.sexp`` file directly in it, sorted by name, hidden files skipped).
Structure and meaning
---------------------
:data:`SCHEMA` (shipped as ``setplay.schema.json`` next to this module, Draft 2020-12) is the
one description of the format's structure: it is generated here from :mod:`.language`'s
vocabulary and limits (zones, play modes, actions, condition leaves and their fields, sizes),
``python -m soccerzoo.envs.full_match.setplays.files --write-schema`` rewrites the file, and a
test asserts the file equals it. Anyone can check a file without SoccerZoo::

    import json, jsonschema
    schema = json.load(open("setplay.schema.json"))
    jsonschema.Draft202012Validator(schema).validate(json.load(open("my_play.json")))

The reader checks a set play's structure against this same schema (compiled once to Python
checks, the first rule broken reported with the JSON path of the place; the tests check the
compiled checks against the ``jsonschema`` package on good and bad files), after the JSON text
itself has passed the limits below (size, nesting, keys given twice, NaN and Infinity, huge
integers, lone surrogates: what a schema cannot see once the text is parsed). Then
:func:`~.language.check_setplay` checks what a schema cannot say: the roles used exist (and
are not both ours and theirs), every step is on one chain from the first without cycles,
behaviours and conditions name the right team's roles, ``abort_time`` is 0 or at least
``wait_time``, boxes are not inverted, conditions are at most 16 levels and 256 nodes. A
library's wrapper (``format``, ``version``, ``setplays``) is checked by the reader; each entry
follows the schema, ``format`` and ``version`` optional.

Strings hold no control characters (Unicode category Cc, such as a NUL byte or an escape, nor
the line and paragraph separators U+2028 and U+2029); only the ``comment`` may hold tabs and
line breaks.

Limits: a file at most :data:`MAX_FILE_BYTES` (4 MiB; pass ``max_bytes`` to read bigger
libraries), nesting at most :data:`MAX_DEPTH` (64) levels, at most one JSON object or list per
8 bytes of the size limit (an object costs tens of bytes once read), at most
:data:`MAX_SETPLAYS` (10 000) set plays per library or folder, plus the set play's own
:data:`~.language.LIMITS` (11 players a side, 32 steps, 16 condition levels, ...). Every problem in a file is a
:class:`~.language.SetplayError` naming the file and the place
(``plays/corner.json: steps[1].behaviours[0].action: unknown behaviour 'kick'``), or the
line and column for text that is not JSON at all.

FCPortugal s-expressions
------------------------
:func:`parse_sexpr` (and :func:`read_setplays` for ``*.sexp`` files) reads the FCPortugal
Setplay Framework's text form, with a hand-written parser (nothing is evaluated)::

    (setplay :name short_corner :id 3 :invertible true
      :playMode corner :kind offensive :ball (pt :x 14.9 :y 9.9)
      :players (list (playerRole :roleName taker) (playerRole :roleName receiver))
      :abortCond (bowner :team opp)
      :steps (seq
        (step :id 0 :waitTime 0.5 :abortTime 8
          :participants (list (at (playerRole :roleName taker) (pt :x 14.9 :y 9.9))
                              (at (playerRole :roleName receiver) (pt :x 11 :y 6)))
          :transitions (list
            (nextStep :id 1 :condition (bowner :players (list (playerRole :roleName receiver)))
              :directives (list
                (do :players (list (playerRole :roleName taker))
                    :actions (list (bto :players (list (playerRole :roleName receiver)))))))))
        (step :id 1 :waitTime 0 :abortTime 5
          :participants (list (at (playerRole :roleName receiver) (pt :x 11 :y 6)))
          :transitions (list
            (finish :condition (bpos :region (rec :x1 14 :y1 -1.1 :x2 16 :y2 1.1))
              :directives (list (do :players (list (playerRole :roleName receiver))
                                    :actions (list (shoot)))))))))

What is read, and how:

* ``setplay``: ``:name``, ``:players`` and ``:steps`` (a ``seq`` or ``list``) are required;
  ``:invertible`` (default true), ``:abortCond`` (default false, never), ``:comment`` (a
  string, or a parenthesised run of words) are read; ``:id`` and ``:version`` are read and
  ignored; ``:parameters`` must be absent or empty. SoccerZoo's additions: ``:playMode``
  (default ``play_on``), ``:kind`` (default ``offensive``), ``:ball (pt ...)`` (default:
  where the first step places the first of our players), ``:idea``, ``:author``.
* Players: ``(playerRole :roleName R)``. A role whose name starts with ``opp`` (``opp1``,
  ``opp_keeper``) is one of *their* players, wherever it first appears; every other role is
  ours and must be listed in ``:players``. ``(player :team opp :number N)`` is the opponent
  role ``oppN``; ``(player :team our|opp)`` with no number (or number 0) means any player of
  a team and is allowed only in ``bowner``. Our concrete players are not supported.
* ``step``: ``:id``, ``:participants`` (each ``(at PLAYER (pt :x X :y Y))``: a participant
  needs a position) and ``:transitions`` are required; ``:waitTime`` and ``:abortTime`` default
  to 0 and are read as given, in seconds; ``:leadPlayer`` is read and ignored. Of the
  transitions, the first ``(nextStep :id M ...)`` or ``(finish ...)`` is taken (its
  ``:condition``, default true, and its ``:directives``); ``(abort ...)`` transitions and
  every later transition are not read (so not checked beyond their parentheses).
* Directives: ``(do :players (list P...) :actions (list A...))``: each player gets the first
  action of the list; the others (FCPortugal's alternatives) are not read. ``(dont ...)`` is
  not supported.
* Actions: ``(pos :region (pt ...))`` is ``move_to``; ``(bto :players (list P))`` is
  ``pass_to`` a role, ``(bto :region (pt ...))`` ``pass_to`` a point (``:type`` is ignored);
  ``(dribble :region (pt ...))``; ``(shoot)``, ``(hold)``, ``(intercept)``;
  ``(mark :players (list OPP))``; ``(stop)`` and ``(wait)`` are ``wait``.
* Conditions: ``(and C C ...)``, ``(or ...)``, ``(not C)``, ``(true)``, ``(false)``;
  ``(bowner :players (list P))`` or ``(bowner :team our|opp)`` is ``ball_owner`` (a role,
  ``"us"`` or ``"them"``); ``(bpos :region R)``; ``(ppos :players (list P) :region R)``
  (``:min`` only 1, ``:max`` at least 1); ``(canShoot :players (list P))``;
  ``(canPassPl :from P :to P)``; ``(playm MODE)`` with a SoccerZoo play mode (or
  ``corner_kick``); ``(time :value T)`` (also spelled ``CondTime``) is ``time_after``.
  One player per condition.
* Regions: ``(pt :x X :y Y)`` is the square of half-side :data:`POINT_RADIUS` (1 m) around
  the point, ``(rec :x1 :y1 :x2 :y2)`` the box between two corners, and SoccerZoo's
  ``(zone :name their_back/center_left)`` a named region.
* Lexical: atoms, ``"strings"`` (``\\"`` and ``\\\\`` escapes), ``;`` comments to the end of the
  line; ``seq`` and ``list`` are interchangeable. A file may hold several ``(setplay ...)``.
* Sizes, checked while reading: a word or string at most 4096 characters, a ``(list ...)`` at
  most 256 items (``:steps`` at most 32), an ``(and ...)`` or ``(or ...)`` at most 256
  operands, at most 11 roles a team.

Any other construct (``markl``, ``oline``, ``clear``, ``tackle``, ``attentionTo``,
``CondClearPassToRegion``, unknown keywords, ...) is a :class:`~.language.SetplayError`
naming it with its line and column; so are unbalanced parentheses and nesting deeper than
:data:`MAX_DEPTH`.
"""

from __future__ import annotations

import argparse
import codecs
import json
import math
import os
import re
import stat
import sys
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ...engine.atomic import atomic_write_text
from ...engine.validation import excerpt
from .language import (
    ACTIONS,
    AREAS,
    CONDITION_LEAVES,
    CONDITION_OPS,
    HORIZONTAL_ZONES,
    KINDS,
    LIMITS,
    PLAY_MODES,
    ROLE_PATTERN,
    TRUE,
    UNPRINTABLE,
    UNPRINTABLE_IN_TEXT,
    VERTICAL_ZONES,
    Behaviour,
    Condition,
    Placement,
    Region,
    Setplay,
    SetplayError,
    Step,
    check_setplay,
    check_text,
)

__all__ = [
    "FORMAT",
    "LIBRARY_FORMAT",
    "VERSION",
    "MAX_FILE_BYTES",
    "MAX_DEPTH",
    "MAX_SETPLAYS",
    "POINT_RADIUS",
    "SCHEMA",
    "SCHEMA_PATH",
    "setplay_to_dict",
    "setplay_from_dict",
    "dumps",
    "dumps_library",
    "loads",
    "loads_setplays",
    "write_setplay",
    "write_library",
    "read_setplay",
    "read_setplays",
    "parse_sexpr",
    "parse_sexprs",
    "schema_text",
    "write_schema",
    "zone_names",
    "schema_error",
]

FORMAT = "soccerzoo-setplay"
LIBRARY_FORMAT = "soccerzoo-setplay-library"
VERSION = 1
MAX_FILE_BYTES = 4 * 1024 * 1024  # per file read (JSON or s-expression)
MAX_DEPTH = 64  # nesting of JSON objects/arrays or of s-expression parentheses
MAX_SETPLAYS = 10_000  # per library file or folder
_BYTES_PER_CONTAINER = 8  # a JSON text of at most N bytes holds at most N / 8 objects and lists
POINT_RADIUS = 1.0  # m: half-side of the square an FCPortugal point region stands for
SCHEMA_PATH = Path(__file__).with_name("setplay.schema.json")

_NAME = LIMITS["name_length"]  # names, roles, ops, zones, idea, author
_COMMENT = LIMITS["comment_length"]  # the comment (check_setplay's limit too)
_WIDTH = 100  # the pretty printer keeps a value on one line up to this width
_SUFFIXES = (".json", ".sexp")

# key order of the written file, and the keys each object may hold
_SETPLAY_REQUIRED = ("name", "play_mode", "kind", "ball", "our_players", "steps")
_SETPLAY_OPTIONAL = ("invertible", "idea", "author", "comment", "their_players", "abort")
_STEP_REQUIRED = ("id", "wait_time", "abort_time", "ours", "behaviours")
_STEP_OPTIONAL = ("theirs", "next_step", "condition")
_FALSE = Condition("false")


# -- small helpers ---------------------------------------------------------------------------------
def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def _clip(text: str, limit: int = 40) -> str:
    return text if len(text) <= limit else text[:limit] + "..."


def _show(value: Any) -> str:
    """A short description of a JSON value for an error message (never the whole of a huge one)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _Invalid):
        return value.text
    if isinstance(value, int) and abs(value) > 10**20:  # repr refuses integers of more than 4300 digits
        return f"an integer of {value.bit_length()} bits"
    if isinstance(value, (int, float)):
        return excerpt(value)
    if isinstance(value, str):
        return f"the string {excerpt(value)}"
    if isinstance(value, Mapping):
        return "an object {...}"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)} items"
    return f"a {type(value).__name__}"


def _resourced(err: SetplayError, source: str | None, prefix: str = "") -> SetplayError:
    """``err`` with its place under ``prefix`` and the file named (unless it already is)."""
    where = (f"{prefix}.{err.where}" if err.where else prefix) if prefix else err.where
    return SetplayError(where, err.message, err.source or source)


# -- JSON text -------------------------------------------------------------------------------------
class _Object(dict):
    """A JSON object as parsed, remembering keys given twice (``json`` would keep the last silently)."""

    duplicates: tuple[str, ...] = ()


def _object_pairs(pairs: list[tuple[str, Any]]) -> _Object:
    obj = _Object(pairs)
    if len(obj) != len(pairs):
        seen: set[str] = set()
        obj.duplicates = tuple(k for k, _ in pairs if k in seen or seen.add(k))
    return obj


class _Invalid:
    """A number JSON's parser allows but a set play can't hold (NaN, Infinity, a 5000-digit
    integer), kept as a value so the error can name its place."""

    __slots__ = ("text",)

    def __init__(self, text: str):
        self.text = text

    def __repr__(self) -> str:  # what excerpt() shows in a message
        return self.text


def _parse_int(text: str) -> int | _Invalid:
    # Python refuses to convert integers of more than 4300 digits with a bare ValueError
    return int(text) if len(text) <= 20 else _Invalid(f"an integer of {len(text)} digits")


def _parse_constant(text: str) -> _Invalid:
    return _Invalid(f"{text} (JSON has no NaN or Infinity)")


# strings (skipped) or brackets: the nesting is measured before json sees the text, whose
# C parser would raise RecursionError on a few thousand levels. An unterminated string runs
# to the end of the text: were it left unmatched, the search would start again at each of
# its quotes, quadratic time on '"\\"\\"\\"...'
_JSON_NESTING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*(?:"|\\?\Z)|[\[\]{}]', re.S)
_SURROGATE_ESCAPE = re.compile(r"\\u[dD][89a-fA-F]")  # how a lone surrogate gets into parsed text
_SURROGATE = re.compile("[\ud800-\udfff]")


def _line_col(text: str, pos: int) -> str:
    line = text.count("\n", 0, pos) + 1
    return f"line {line}, column {pos - (text.rfind(chr(10), 0, pos) + 1) + 1}"


def _check_json_depth(text: str, max_containers: int) -> None:
    """Nesting at most :data:`MAX_DEPTH` and at most ``max_containers`` objects and lists in all
    (each costs tens of bytes once parsed: ``[{},{},...]`` would take 30 times its size)."""
    depth = containers = 0
    for m in _JSON_NESTING.finditer(text):
        ch = m.group()
        if ch in "[{":
            depth += 1
            containers += 1
            if depth > MAX_DEPTH:
                raise SetplayError(_line_col(text, m.start()), f"nested deeper than {MAX_DEPTH} levels")
            if containers > max_containers:
                message = f"more than {max_containers} objects and lists in all (one per {_BYTES_PER_CONTAINER} bytes)"
                raise SetplayError(_line_col(text, m.start()), message)
        elif ch in "]}":
            depth -= 1


def _decode(data: bytes, source: str | None) -> str:
    if data.startswith(codecs.BOM_UTF8):  # some editors write one; it is still UTF-8
        data = data[len(codecs.BOM_UTF8) :]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        col = err.start - (data.rfind(b"\n", 0, err.start) + 1) + 1
        raise SetplayError(
            f"line {line}, column {col}", f"not UTF-8 text (byte 0x{data[err.start]:02x})", source
        ) from None


def _check_text_values(where: str, value: Any) -> None:
    """The first key given twice, number JSON cannot hold here (:class:`_Invalid`) or lone
    surrogate, in document order: what a JSON Schema cannot see once the text is parsed."""
    if isinstance(value, _Invalid):
        problem = "is too large an integer" if value.text.startswith("an integer") else "must be a finite number"
        raise SetplayError(where, f"{problem}, got {value.text}")
    if isinstance(value, str):
        if _SURROGATE.search(value):
            raise SetplayError(where, "holds a lone surrogate (a \\ud800-\\udfff escape): not Unicode text")
    elif isinstance(value, dict):
        duplicates = getattr(value, "duplicates", ())
        if duplicates:
            raise SetplayError(_join(where, _clip(duplicates[0])), "key given twice in one object")
        for k, v in value.items():
            if _SURROGATE.search(k):
                raise SetplayError(f"{where} (a key)", "holds a lone surrogate: not Unicode text")
            _check_text_values(_join(where, _clip(k)), v)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_text_values(f"{where}[{i}]", v)


def _parse_json(text: str | bytes, source: str | None, limit: int = MAX_FILE_BYTES) -> Any:
    """The JSON value of ``text``, every object an :class:`_Object`; :class:`SetplayError` for
    text over ``limit``, nested deeper than :data:`MAX_DEPTH`, with a key given twice, NaN,
    Infinity, an integer of more than 20 digits or a lone surrogate, naming the place."""
    if isinstance(text, (bytes, bytearray)):
        if len(text) > limit:
            raise SetplayError("", f"{len(text)} bytes, more than the limit of {limit}", source)
        text = _decode(bytes(text), source)
    if not isinstance(text, str):
        raise SetplayError("", f"JSON text must be a str or bytes, got {type(text).__name__}", source)
    if len(text) > limit:
        raise SetplayError("", f"{len(text)} characters, more than the limit of {limit}", source)
    text = text.removeprefix("\ufeff")
    odd: list[bool] = []  # whether anything needs _check_text_values (rarely: it walks the whole value)

    def pairs(items: list[tuple[str, Any]]) -> _Object:
        obj = _object_pairs(items)
        if obj.duplicates:
            odd.append(True)
        return obj

    def integer(digits: str) -> int | _Invalid:
        if len(digits) > 20:
            odd.append(True)
        return _parse_int(digits)

    def constant(name: str) -> _Invalid:
        odd.append(True)
        return _parse_constant(name)

    try:
        _check_json_depth(text, max(1, limit // _BYTES_PER_CONTAINER))
        value = json.loads(text, object_pairs_hook=pairs, parse_constant=constant, parse_int=integer)
        if odd or _SURROGATE_ESCAPE.search(text):
            _check_text_values("", value)
        return value
    except SetplayError as err:
        raise _resourced(err, source) from None
    except json.JSONDecodeError as err:
        raise SetplayError(f"line {err.lineno}, column {err.colno}", f"invalid JSON: {err.msg}", source) from None
    except RecursionError:  # not reached after the depth check; kept so it can never escape
        raise SetplayError("", f"nested deeper than {MAX_DEPTH} levels", source) from None
    except ValueError as err:  # pragma: no cover - any other refusal of the parser
        raise SetplayError("", f"invalid JSON: {err}", source) from None


def _plain_json(where: str, value: Any, depth: int = 1) -> Any:
    """A value built in Python as the parser would have given it: tuples as lists, every key a
    string, nesting at most :data:`MAX_DEPTH` (a cyclic value stops there), finite floats,
    integers of at most 20 digits, no lone surrogates; :class:`SetplayError` naming the place."""
    if depth > MAX_DEPTH:
        raise SetplayError(where, f"nested deeper than {MAX_DEPTH} levels")
    if isinstance(value, Mapping):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise SetplayError(where, f"keys must be strings, got {_show(k)}")
            if _SURROGATE.search(k):
                raise SetplayError(f"{where} (a key)", "holds a lone surrogate: not Unicode text")
            out[k] = _plain_json(_join(where, _clip(k)), v, depth + 1)
        return out
    if isinstance(value, (list, tuple)):
        return [_plain_json(f"{where}[{i}]", v, depth + 1) for i, v in enumerate(value)]
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int) and abs(value) >= 10**20:
        raise SetplayError(where, f"is too large an integer, got {_show(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise SetplayError(where, f"must be a finite number, got {_show(value)}")
    if isinstance(value, str) and _SURROGATE.search(value):
        raise SetplayError(where, "holds a lone surrogate (a \\ud800-\\udfff escape): not Unicode text")
    return value  # anything else is the schema's to refuse (not a JSON type)


# -- JSON values: checks of single values (also the clustering artefact's) ----------------------
def _obj(where: str, value: Any, required: Sequence[str], optional: Sequence[str], what: str) -> Mapping:
    if not isinstance(value, Mapping):
        raise SetplayError(where, f"must be an object {{...}} ({what}), got {_show(value)}")
    duplicates = getattr(value, "duplicates", ())
    if duplicates:
        raise SetplayError(_join(where, _clip(duplicates[0])), "key given twice in one object")
    for key in value:
        if not isinstance(key, str):
            raise SetplayError(where, f"keys must be strings, got {_show(key)}")
        if key not in required and key not in optional:
            known = [*required, *optional]
            raise SetplayError(_join(where, _clip(key)), f"unknown key; the keys of {what} are {known}")
    for key in required:
        if key not in value:
            raise SetplayError(where, f"missing key {key!r} ({what} needs {list(required)})")
    return value


def _num(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SetplayError(where, f"must be a number, got {_show(value)}")
    try:
        out = float(value)
    except OverflowError:
        raise SetplayError(where, "is too large a number") from None
    if not math.isfinite(out):
        raise SetplayError(where, f"must be a finite number, got {_show(value)}")
    return out


def _int(where: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise SetplayError(where, f"must be an integer, got {_show(value)}")
    if abs(value) > 10**9:  # before check_setplay, whose messages repr the value
        raise SetplayError(where, f"is too large an integer, got {_show(value)}")
    return value


def _str(where: str, value: Any, limit: int = _NAME, lines: bool = False) -> str:
    """A string of at most ``limit`` characters, Unicode text without control characters
    (``lines``: free text, which may hold tabs and line breaks)."""
    if not isinstance(value, str):
        raise SetplayError(where, f"must be a string, got {_show(value)}")
    check_text(where, value, limit, lines=lines)
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        raise SetplayError(where, "holds a lone surrogate (a \\ud800-\\udfff escape): not Unicode text") from None
    return value


def _bool(where: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise SetplayError(where, f"must be true or false, got {_show(value)}")
    return value


def _list(where: str, value: Any, limit: int, what: str) -> Sequence:
    if not isinstance(value, (list, tuple)):
        raise SetplayError(where, f"must be a list [...] of {what}, got {_show(value)}")
    if len(value) > limit:
        raise SetplayError(where, f"has {len(value)} items, more than the limit of {limit}")
    return value


def _pair(where: str, value: Any) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise SetplayError(where, f"must be a pair [x, y] of numbers, got {_show(value)}")
    return (_num(f"{where}[0]", value[0]), _num(f"{where}[1]", value[1]))


# -- JSON values to set plays: the schema checks the structure, check_setplay the meaning ------------
def _region(d: Mapping) -> Region:
    if "box" not in d:
        return Region.named(d["zone"])
    x0, x1, y0, y1 = (float(v) for v in d["box"])
    return Region(x0, x1, y0, y1, d.get("zone"))


def _condition(d: Mapping) -> Condition:
    op = d["op"]
    if op in CONDITION_OPS:
        return Condition(op, tuple(_condition(c) for c in d["children"]))
    args: dict[str, Any] = {}
    for name in CONDITION_LEAVES[op]:
        v = d[name]
        args[name] = _region(v) if name == "region" else float(v) if name == "value" else v
    return Condition(op, **args)


def _step(d: Mapping) -> Step:
    place = lambda key: tuple(Placement(p["role"], float(p["x"]), float(p["y"])) for p in d.get(key, ()))
    behaviours = tuple(
        Behaviour(
            b["role"],
            b["action"],
            (float(b["point"][0]), float(b["point"][1])) if "point" in b else None,
            b.get("target"),
        )
        for b in d["behaviours"]
    )
    next_step = d.get("next_step")
    return Step(
        int(d["id"]),
        float(d["wait_time"]),
        float(d["abort_time"]),
        place("ours"),
        place("theirs"),
        behaviours,
        None if next_step is None else int(next_step),
        _condition(d["condition"]) if "condition" in d else TRUE,
    )


def _setplay(d: Mapping) -> Setplay:
    """The set play of a value that follows :data:`SCHEMA` (not yet :func:`check_setplay`'d)."""
    return Setplay(
        name=d["name"],
        play_mode=d["play_mode"],
        kind=d["kind"],
        ball=(float(d["ball"][0]), float(d["ball"][1])),
        our_players=tuple(d["our_players"]),
        their_players=tuple(d.get("their_players", ())),
        abort=_condition(d["abort"]) if "abort" in d else _FALSE,
        steps=tuple(_step(s) for s in d["steps"]),
        invertible=d.get("invertible", True),
        idea=d.get("idea", ""),
        author=d.get("author", ""),
        comment=d.get("comment", ""),
    )


def _read_setplay(value: Any, entry: bool = False) -> Setplay:
    """The set play of a parsed JSON value: its structure checked against :data:`SCHEMA`, then
    its meaning by :func:`check_setplay` (``entry``: a library's, ``format`` and ``version`` optional)."""
    _check_structure(value, entry)
    return check_setplay(_setplay(value))


def setplay_from_dict(d: Mapping[str, Any], source: str | None = None) -> Setplay:
    """The set play a dict of the JSON format describes (see the module docs), checked.

    Strict: unknown or missing keys and wrong types are :class:`SetplayError` naming the
    place (``steps[2].behaviours[0].action``) and ``source`` (a file name, for messages). The
    structure is :data:`SCHEMA`'s; a dict built in Python may hold tuples for lists.
    """
    try:
        if not isinstance(d, _Object):  # not from the JSON reader, which has checked these already
            d = _plain_json("", d)
        return _read_setplay(d)
    except SetplayError as err:
        raise _resourced(err, source) from None


def _library(value: Any, source: str | None) -> list[Setplay]:
    try:
        d = _obj("", value, ("format", "version", "setplays"), (), "a set-play library")
        version = d["version"]
        if isinstance(version, bool) or version != VERSION or not isinstance(version, int):
            raise SetplayError("version", f"this SoccerZoo reads version {VERSION}, got {_show(version)}")
        entries = _list("setplays", d["setplays"], MAX_SETPLAYS, "set plays")
    except SetplayError as err:
        raise _resourced(err, source) from None
    out = []
    for i, entry in enumerate(entries):
        try:
            out.append(_read_setplay(entry, entry=True))
        except SetplayError as err:
            raise _resourced(err, source, f"setplays[{i}]") from None
    return out


def _from_json(value: Any, source: str | None, library: bool) -> list[Setplay]:
    if not isinstance(value, Mapping):
        raise SetplayError("", f"a set-play file holds one JSON object {{...}}, got {_show(value)}", source)
    if value.get("format") == LIBRARY_FORMAT:
        if not library:
            raise SetplayError("format", "this file is a library of set plays: read it with read_setplays", source)
        return _library(value, source)
    try:
        return [_read_setplay(value)]
    except SetplayError as err:
        raise _resourced(err, source) from None


def loads(text: str | bytes, source: str | None = None) -> Setplay:
    """The set play of a one-set-play JSON text (bytes must be UTF-8)."""
    return _from_json(_parse_json(text, source), source, library=False)[0]


def loads_setplays(text: str | bytes, source: str | None = None) -> list[Setplay]:
    """The set plays of a JSON text holding one set play or a library."""
    return _from_json(_parse_json(text, source), source, library=True)


# -- set plays to JSON ---------------------------------------------------------------------------------
def _region_dict(r: Region, where: str) -> dict[str, Any]:
    box = [float(r.x_min), float(r.x_max), float(r.y_min), float(r.y_max)]
    if r.zone is None:
        return {"box": box}
    try:
        named = Region.named(r.zone)
    except SetplayError as err:
        raise SetplayError(_join(where, "zone"), err.message) from None
    # a zone whose box is not exactly the zone's (a mirrored one, off by rounding) keeps its box
    return {"zone": r.zone} if named == r else {"zone": r.zone, "box": box}


def _condition_dict(c: Condition, where: str) -> dict[str, Any]:
    out: dict[str, Any] = {"op": c.op}
    if c.op in CONDITION_OPS:
        out["children"] = [_condition_dict(k, f"{where}.children[{i}]") for i, k in enumerate(c.children)]
        return out
    for name in CONDITION_LEAVES[c.op]:
        v = getattr(c, name)
        out[name] = _region_dict(v, _join(where, name)) if name == "region" else float(v) if name == "value" else v
    return out


def _setplay_dict(sp: Setplay, top: bool) -> dict[str, Any]:
    out: dict[str, Any] = {"format": FORMAT, "version": VERSION} if top else {}
    out |= {
        "name": sp.name,
        "play_mode": sp.play_mode,
        "kind": sp.kind,
        "ball": [float(sp.ball[0]), float(sp.ball[1])],
        "invertible": sp.invertible,
        "idea": sp.idea,
        "author": sp.author,
        "comment": sp.comment,
        "our_players": list(sp.our_players),
        "their_players": list(sp.their_players),
        "abort": _condition_dict(sp.abort, "abort"),
        "steps": [],
    }
    for i, s in enumerate(sp.steps):
        behaviours = []
        for b in s.behaviours:
            entry: dict[str, Any] = {"role": b.role, "action": b.action}
            if b.point is not None:
                entry["point"] = [float(b.point[0]), float(b.point[1])]
            if b.target is not None:
                entry["target"] = b.target
            behaviours.append(entry)
        place = lambda ps: [{"role": p.role, "x": float(p.x), "y": float(p.y)} for p in ps]
        out["steps"].append(
            {
                "id": s.id,
                "wait_time": float(s.wait_time),
                "abort_time": float(s.abort_time),
                "ours": place(s.ours),
                "theirs": place(s.theirs),
                "behaviours": behaviours,
                "next_step": s.next_step,
                "condition": _condition_dict(s.condition, f"steps[{i}].condition"),
            }
        )
    return out


def setplay_to_dict(sp: Setplay) -> dict[str, Any]:
    """The JSON-format dict of a set play (checked first), every key written, defaults included."""
    check_setplay(sp)
    return _setplay_dict(sp, top=True)


def _tree(value: Any) -> tuple[str, list | None, str]:
    """``(one-line JSON, children as (key or "", subtree), brackets)``, built bottom-up so each
    node is serialised once."""
    if isinstance(value, dict) and value:
        kids = [(json.dumps(k, ensure_ascii=False) + ": ", _tree(v)) for k, v in value.items()]
        return "{" + ", ".join(k + t[0] for k, t in kids) + "}", kids, "{}"
    if isinstance(value, list) and value:
        kids = [("", _tree(v)) for v in value]
        return "[" + ", ".join(t[0] for _, t in kids) + "]", kids, "[]"
    return json.dumps(value, ensure_ascii=False, allow_nan=False), None, ""


def _print(tree: tuple[str, list | None, str], level: int, used: int, out: list[str]) -> None:
    flat, kids, brackets = tree
    if kids is None or 2 * level + used + len(flat) <= _WIDTH:
        out.append(flat)
        return
    out.append(brackets[0] + "\n")
    for i, (key, sub) in enumerate(kids):
        out.append("  " * (level + 1) + key)
        _print(sub, level + 1, len(key) + 1, out)
        out.append(",\n" if i < len(kids) - 1 else "\n")
    out.append("  " * level + brackets[1])


def _pretty(value: Any) -> str:
    out: list[str] = []
    _print(_tree(value), 0, 0, out)
    text = "".join(out) + "\n"
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        raise SetplayError("", "a string holds a lone surrogate, which UTF-8 files cannot hold") from None
    return text


def dumps(sp: Setplay) -> str:
    """The JSON text of a one-set-play file (pretty-printed, ends with a newline)."""
    return _pretty(setplay_to_dict(sp))


def dumps_library(setplays: Iterable[Setplay]) -> str:
    """The JSON text of a library file holding ``setplays``."""
    entries = []
    for i, sp in enumerate(setplays):
        try:
            check_setplay(sp)
            entries.append(_setplay_dict(sp, top=False))
        except SetplayError as err:
            raise _resourced(err, None, f"setplays[{i}]") from None
    return _pretty({"format": LIBRARY_FORMAT, "version": VERSION, "setplays": entries})


def write_setplay(sp: Setplay, path: str | os.PathLike[str]) -> None:
    """Write ``sp`` to ``path`` as a one-set-play JSON file, atomically (parent folders created)."""
    atomic_write_text(path, dumps(sp))


def write_library(setplays: Iterable[Setplay], path: str | os.PathLike[str]) -> None:
    """Write ``setplays`` to ``path`` as one library JSON file, atomically."""
    atomic_write_text(path, dumps_library(setplays))


# -- reading files ---------------------------------------------------------------------------------
def _is_folder(path: Path) -> bool:
    """Whether ``path`` is a folder; :class:`SetplayError` for a path the system refuses (too long)."""
    try:
        return path.is_dir()
    except OSError as err:
        raise SetplayError("", f"cannot read: {err.strerror or err}", str(path)) from None


def _read_text(path: Path, max_bytes: int) -> str:
    source = str(path)
    try:
        st = path.stat()
    except FileNotFoundError:
        raise SetplayError("", "cannot read: no such file or folder", source) from None
    except OSError as err:
        raise SetplayError("", f"cannot read: {err.strerror or err}", source) from None
    except ValueError as err:  # a NUL byte in the path
        raise SetplayError("", f"not a usable path: {err}", source) from None
    if not stat.S_ISREG(st.st_mode):
        raise SetplayError("", "not a regular file", source)
    if st.st_size > max_bytes:
        raise SetplayError("", f"the file is {st.st_size} bytes, more than the limit of {max_bytes}", source)
    try:
        with open(path, "rb") as f:
            data = f.read(max_bytes + 1)  # the file may have grown since stat
    except OSError as err:
        raise SetplayError("", f"cannot read: {err.strerror or err}", source) from None
    if len(data) > max_bytes:
        raise SetplayError("", f"the file is more than the limit of {max_bytes} bytes", source)
    return _decode(data, source)


def _read_file(path: Path, max_bytes: int, library: bool) -> list[Setplay]:
    text = _read_text(path, max_bytes)
    source = str(path)
    if path.suffix == ".sexp":
        return _parse_sexprs(text, source, max_bytes, one=not library)
    value = _parse_json(text, source, limit=max_bytes)  # the size was checked above, against max_bytes
    return _from_json(value, source, library)


def read_setplay(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES) -> Setplay:
    """The set play of a one-set-play file (JSON, or an ``.sexp`` file holding one ``(setplay ...)``)."""
    return _read_file(Path(path), max_bytes, library=False)[0]


def _setplay_file(entry: os.DirEntry) -> bool:
    """A ``*.json`` or ``*.sexp`` file of a folder, not hidden."""
    return entry.name.endswith(_SUFFIXES) and not entry.name.startswith(".") and entry.is_file()


def read_setplays(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES) -> list[Setplay]:
    """The set plays of a file (one set play, a library or ``.sexp``) or of a folder.

    A folder gives those of every ``*.json`` and ``*.sexp`` file directly in it (not in
    subfolders; hidden files skipped), in the order of the file names; a folder without
    any is an error. ``max_bytes`` limits each file.
    """
    folder = Path(path)
    if not _is_folder(folder):
        return _read_file(folder, max_bytes, library=True)
    try:
        with os.scandir(folder) as entries:
            names = sorted(e.name for e in entries if _setplay_file(e))
    except OSError as err:
        raise SetplayError("", f"cannot list the folder: {err.strerror or err}", str(folder)) from None
    if not names:
        raise SetplayError("", "the folder holds no set-play files (*.json, *.sexp)", str(folder))
    if len(names) > MAX_SETPLAYS:  # each holds at least one: refused before any is read
        message = f"the folder holds {len(names)} set-play files, more than the limit of {MAX_SETPLAYS} set plays"
        raise SetplayError("", message, str(folder))
    files = [folder / n for n in names]
    out: list[Setplay] = []
    for f in files:
        out.extend(_read_file(f, max_bytes, library=True))
        if len(out) > MAX_SETPLAYS:
            raise SetplayError("", f"more than {MAX_SETPLAYS} set plays in the folder", str(folder))
    return out


# -- FCPortugal s-expressions ------------------------------------------------------------------------
class _Atom:
    __slots__ = ("text", "pos", "quoted")

    def __init__(self, text: str, pos: int, quoted: bool):
        self.text, self.pos, self.quoted = text, pos, quoted


class _List:
    __slots__ = ("items", "pos")

    def __init__(self, pos: int):
        self.items: list[_Atom | _List] = []
        self.pos = pos


_Node = _Atom | _List
# blanks and ; comments (possessive: never re-split on backtracking), then ( | ) | "string" |
# atom | a '"' never closed | the end of the text (so trailing blanks are not searched again)
_SEXP_TOKEN = re.compile(r'(?:\s+|;[^\n]*)*+(?:(\()|(\))|"([^"\\]*(?:\\.[^"\\]*)*)"|([^\s()";]+)|(")|(\Z))', re.S)
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d{1,3})?")
_INTEGER = re.compile(r"[-+]?\d{1,9}")
_SEXP_MODES = {m: m for m in PLAY_MODES} | {"corner_kick": "corner"}
# items of one (list ...) and operands of one (and ...): bounded while reading, so that a huge
# list is refused before it is mapped (role look-ups over an unbounded list were quadratic)
_SEXP_ITEMS = LIMITS["condition_nodes"]


class _SexpReader:
    """Tokenises and parses the text into lists and atoms, then maps the forms to set plays."""

    def __init__(self, text: str, source: str | None):
        self.text, self.source = text, source
        self.ours: list[str] = []
        self.theirs: list[str] = []
        self.declaring = False

    # lexical ------------------------------------------------------------------------------------
    def error(self, at: _Node | int, message: str) -> SetplayError:
        pos = at if isinstance(at, int) else at.pos
        return SetplayError(_line_col(self.text, pos), message, self.source)

    def parse(self) -> list[_Node]:
        text, top = self.text, _List(0)
        stack = [top]
        # every non-blank character starts a token, so the matches cover the text without gaps
        for m in _SEXP_TOKEN.finditer(text):
            kind = m.lastindex
            pos = m.start(kind)
            if kind == 1:  # (
                if len(stack) > MAX_DEPTH:
                    raise self.error(pos, f"nested deeper than {MAX_DEPTH} levels")
                node = _List(pos)
                stack[-1].items.append(node)
                stack.append(node)
            elif kind == 2:  # )
                if len(stack) == 1:
                    raise self.error(pos, "unbalanced parentheses: a ')' closes nothing")
                stack.pop()
            elif kind == 6:  # the end
                break
            elif kind == 5:  # a '"' that no closing '"' follows
                raise self.error(pos, "unterminated string: a '\"' without its closing '\"'")
            else:
                value = m.group(4) if kind == 4 else re.sub(r"\\(.)", r"\1", m.group(3), flags=re.S)
                if len(value) > _COMMENT:
                    raise self.error(pos, f"a word or string longer than {_COMMENT} characters")
                stack[-1].items.append(_Atom(value, pos, kind == 3))
        if len(stack) > 1:
            raise self.error(stack[-1], "unbalanced parentheses: this '(' is never closed")
        return top.items

    # forms --------------------------------------------------------------------------------------
    def form(self, node: _Node, what: str) -> tuple[str, list[_Node], dict[str, _Node]]:
        """``(head :key value ... positional ...)`` as ``(head, positional, keywords)``."""
        if not isinstance(node, _List) or not node.items:
            shown = f"{_clip(node.text)!r}" if isinstance(node, _Atom) else "()"
            raise self.error(node, f"expected {what}, got {shown}")
        head = node.items[0]
        if not isinstance(head, _Atom) or head.quoted or head.text.startswith(":"):
            raise self.error(node, f"expected {what}: a form starts with its name, as in (pt :x 1 :y 2)")
        positional, keywords = [], {}
        items, i = node.items, 1
        while i < len(items):
            item = items[i]
            if isinstance(item, _Atom) and not item.quoted and item.text.startswith(":") and len(item.text) > 1:
                key = item.text[1:]
                if i + 1 >= len(items) or (isinstance(items[i + 1], _Atom) and items[i + 1].text.startswith(":")):
                    raise self.error(item, f"keyword :{_clip(key)} has no value")
                if key in keywords:
                    raise self.error(item, f"keyword :{_clip(key)} given twice")
                keywords[key] = items[i + 1]
                i += 2
            else:
                positional.append(item)
                i += 1
        return head.text, positional, keywords

    def expect(
        self,
        node: _Node,
        parts: tuple[str, list[_Node], dict[str, _Node]],
        allowed: Sequence[str] = (),
        required: Sequence[str] = (),
        args: int = 0,
    ) -> None:
        """Only ``allowed`` keywords, all the ``required`` ones, and ``args`` positional arguments (-1: any)."""
        name, positional, keywords = parts
        for key in keywords:
            if key not in allowed:
                known = " ".join(":" + k for k in allowed) or "no keywords"
                raise self.error(node, f"({name} ...) has an unknown or unsupported keyword :{_clip(key)} ({known})")
        for key in required:
            if key not in keywords:
                raise self.error(node, f"({name} ...) needs :{key}")
        if args >= 0 and len(positional) != args:
            raise self.error(node, f"({name} ...) takes {args} argument(s) besides keywords, got {len(positional)}")

    def items(self, node: _Node, what: str, limit: int = _SEXP_ITEMS) -> list[_Node]:
        """The items of a ``(list ...)`` (or ``(seq ...)``), at most ``limit`` of them."""
        parts = self.form(node, f"(list ...) of {what}")
        if parts[0] not in ("list", "seq"):
            raise self.error(node, f"expected (list ...) of {what}, got ({_clip(parts[0])} ...)")
        self.expect(node, parts, args=-1)
        if len(parts[1]) > limit:
            raise self.error(node, f"(list ...) of {what} has {len(parts[1])} items, more than the limit of {limit}")
        return parts[1]

    # atoms --------------------------------------------------------------------------------------
    def word(self, node: _Node, what: str = "a name") -> str:
        if not isinstance(node, _Atom):
            raise self.error(node, f"expected {what}, got a (...) form")
        return node.text

    def number(self, node: _Node) -> float:
        if not isinstance(node, _Atom) or node.quoted or not _NUMBER.fullmatch(node.text):
            raise self.error(node, f"expected a number, got {self.shown(node)}")
        return float(node.text)

    def integer(self, node: _Node) -> int:
        if not isinstance(node, _Atom) or node.quoted or not _INTEGER.fullmatch(node.text):
            raise self.error(node, f"expected an integer, got {self.shown(node)}")
        return int(node.text)

    def boolean(self, node: _Node) -> bool:
        if not isinstance(node, _Atom) or node.text not in ("true", "false"):
            raise self.error(node, f"expected true or false, got {self.shown(node)}")
        return node.text == "true"

    def shown(self, node: _Node) -> str:
        if isinstance(node, _Atom):
            return repr(_clip(node.text))
        head = node.items[0] if node.items else None
        return f"({_clip(head.text)} ...)" if isinstance(head, _Atom) else "a (...) form"

    def mode(self, node: _Node) -> str:
        mode = self.word(node, "a play mode")
        if mode not in _SEXP_MODES:
            raise self.error(node, f"unknown play mode {_clip(mode)!r}; known: {list(_SEXP_MODES)}")
        return _SEXP_MODES[mode]

    # players and geometry -------------------------------------------------------------------------
    def player(self, node: _Node, team_ok: bool = False) -> str:
        """The role a player reference names (``"us"``/``"them"`` for a whole team where allowed)."""
        parts = self.form(node, "a player (playerRole :roleName R)")
        if parts[0] == "playerRole":
            self.expect(node, parts, ("roleName",), ("roleName",))
            name = self.word(parts[2]["roleName"], "a role name")
        elif parts[0] == "player":
            self.expect(node, parts, ("team", "number"), ("team",))
            team = self.word(parts[2]["team"], "a team")
            if team not in ("our", "opp"):
                raise self.error(node, f"a team is 'our' or 'opp', got {_clip(team)!r}")
            number = self.integer(parts[2]["number"]) if "number" in parts[2] else 0
            if number == 0:
                if not team_ok:
                    raise self.error(node, "any player of a team, (player :team T), is only supported in (bowner ...)")
                return "us" if team == "our" else "them"
            if team == "our":
                raise self.error(node, "our concrete players (player :team our :number N) are not supported: use roles")
            name = f"opp{number}"
        else:
            raise self.error(node, f"expected a player (playerRole :roleName R), got ({_clip(parts[0])} ...)")
        if name.startswith("opp"):
            if name not in self.theirs:
                self.new_role(node, self.theirs, name, "their")
        elif self.declaring:
            self.new_role(node, self.ours, name, "our")  # a role named twice is reported by check_setplay
        elif name not in self.ours:
            raise self.error(node, f"role {_clip(name)!r} is not one of the set play's :players {self.ours}")
        return name

    def new_role(self, node: _Node, roles: list[str], name: str, team: str) -> None:
        """Add ``name`` to ``roles``: at most :data:`~.language.LIMITS` ``["players"]`` a team."""
        if len(roles) >= LIMITS["players"]:
            raise self.error(node, f"more than {LIMITS['players']} of {team} roles: {excerpt(name)} is one too many")
        roles.append(name)

    def one_player(self, node: _Node, team_ok: bool = False) -> str:
        """A player given alone or as a one-item (list ...)."""
        head = node.items[0] if isinstance(node, _List) and node.items else None
        if isinstance(head, _Atom) and head.text in ("list", "seq"):
            players = self.items(node, "players")
            if len(players) != 1:
                raise self.error(node, f"exactly one player is supported here, got {len(players)}")
            return self.player(players[0], team_ok)
        return self.player(node, team_ok)

    def point(self, node: _Node) -> tuple[float, float]:
        parts = self.form(node, "a point (pt :x X :y Y)")
        if parts[0] != "pt":
            raise self.error(node, f"expected a point (pt :x X :y Y), got ({_clip(parts[0])} ...)")
        self.expect(node, parts, ("x", "y"), ("x", "y"))
        return (self.number(parts[2]["x"]), self.number(parts[2]["y"]))

    def region(self, node: _Node) -> Region:
        parts = self.form(node, "a region (pt ...), (rec ...) or (zone ...)")
        name, _, kw = parts
        if name == "pt":
            x, y = self.point(node)
            return Region.around(x, y, POINT_RADIUS)
        if name == "rec":
            self.expect(node, parts, ("x1", "y1", "x2", "y2"), ("x1", "y1", "x2", "y2"))
            x1, y1, x2, y2 = (self.number(kw[k]) for k in ("x1", "y1", "x2", "y2"))
            return Region(min(x1, x2), max(x1, x2), min(y1, y2), max(y1, y2))
        if name == "zone":
            self.expect(node, parts, ("name",), ("name",))
            try:
                return Region.named(self.word(kw["name"], "a zone name"))
            except SetplayError as err:
                raise self.error(node, err.message) from None
        raise self.error(node, f"unsupported region ({_clip(name)} ...): use (pt ...), (rec ...) or (zone ...)")

    # conditions and actions -----------------------------------------------------------------------
    def condition(self, node: _Node) -> Condition:
        if isinstance(node, _Atom) and not node.quoted and node.text in ("true", "false"):
            return Condition(node.text)
        parts = self.form(node, "a condition")
        name, positional, kw = parts
        if name in ("and", "or"):
            self.expect(node, parts, args=-1)
            if len(positional) > _SEXP_ITEMS:
                message = f"({name} ...) has {len(positional)} operands, more than the limit of {_SEXP_ITEMS}"
                raise self.error(node, message)
            return Condition(name, tuple(self.condition(c) for c in positional))
        if name == "not":
            self.expect(node, parts, args=1)
            return Condition("not", (self.condition(positional[0]),))
        if name in ("true", "false"):
            self.expect(node, parts)
            return Condition(name)
        if name == "bowner":
            self.expect(node, parts, ("players", "team"))
            if ("players" in kw) == ("team" in kw):
                raise self.error(node, "(bowner ...) needs one of :players (list P) and :team our|opp")
            if "team" in kw:
                team = self.word(kw["team"], "a team")
                if team not in ("our", "opp"):
                    raise self.error(kw["team"], f"a team is 'our' or 'opp', got {_clip(team)!r}")
                return Condition("ball_owner", target="us" if team == "our" else "them")
            return Condition("ball_owner", target=self.one_player(kw["players"], team_ok=True))
        if name == "bpos":
            self.expect(node, parts, ("region",), ("region",))
            return Condition("ball_in", region=self.region(kw["region"]))
        if name == "ppos":
            self.expect(node, parts, ("players", "region", "min", "max"), ("players", "region"))
            if "min" in kw and self.integer(kw["min"]) != 1:
                raise self.error(kw["min"], "(ppos ...) supports only :min 1 (one player)")
            if "max" in kw and self.integer(kw["max"]) < 1:
                raise self.error(kw["max"], "(ppos ...) needs :max of at least 1")
            role = self.one_player(kw["players"])
            return Condition("player_in", role=role, region=self.region(kw["region"]))
        if name == "canShoot":
            self.expect(node, parts, ("players",), ("players",))
            return Condition("can_shoot", role=self.one_player(kw["players"]))
        if name == "canPassPl":
            self.expect(node, parts, ("from", "to"), ("from", "to"))
            return Condition("can_pass", role=self.one_player(kw["from"]), target=self.one_player(kw["to"]))
        if name == "playm":
            self.expect(node, parts, args=1)
            return Condition("play_mode", mode=self.mode(positional[0]))
        if name in ("time", "CondTime"):
            self.expect(node, parts, ("value",), ("value",))
            return Condition("time_after", value=self.number(kw["value"]))
        raise self.error(node, f"unsupported condition ({_clip(name)} ...)")

    def behaviour(self, node: _Node, role: str) -> Behaviour:
        parts = self.form(node, "an action")
        name, _, kw = parts
        if name in ("pos", "dribble"):
            self.expect(node, parts, ("region",), ("region",))
            return Behaviour(role, "move_to" if name == "pos" else "dribble", point=self.point(kw["region"]))
        if name == "bto":
            self.expect(node, parts, ("players", "region", "type"))
            if "type" in kw and self.word(kw["type"], "a pass type") not in ("normal", "fast", "slow"):
                raise self.error(kw["type"], "a pass :type is normal, fast or slow")
            if ("players" in kw) == ("region" in kw):
                raise self.error(node, "(bto ...) needs one of :players (list P) and :region (pt ...)")
            if "players" in kw:
                return Behaviour(role, "pass_to", target=self.one_player(kw["players"]))
            return Behaviour(role, "pass_to", point=self.point(kw["region"]))
        if name in ("shoot", "hold", "intercept", "stop", "wait"):
            self.expect(node, parts)
            return Behaviour(role, "wait" if name == "stop" else name)
        if name == "mark":
            self.expect(node, parts, ("players",), ("players",))
            return Behaviour(role, "mark", target=self.one_player(kw["players"]))
        raise self.error(node, f"unsupported action ({_clip(name)} ...)")

    # steps and set plays --------------------------------------------------------------------------
    def step(self, node: _Node) -> Step:
        parts = self.form(node, "a step (step :id N ...)")
        name, _, kw = parts
        if name != "step":
            raise self.error(node, f"expected a step (step :id N ...), got ({_clip(name)} ...)")
        if "condition" in kw:
            raise self.error(kw["condition"], "a step's own :condition is not supported: put it on a transition")
        allowed = ("id", "waitTime", "abortTime", "participants", "leadPlayer", "transitions")
        self.expect(node, parts, allowed, ("id", "participants", "transitions"))
        ours, theirs = [], []
        for p in self.items(kw["participants"], "participants"):
            at = self.form(p, "a participant (at PLAYER (pt :x X :y Y))")
            if at[0] != "at":
                raise self.error(p, "a participant needs a position: (at (playerRole :roleName R) (pt :x X :y Y))")
            self.expect(p, at, args=2)
            role = self.player(at[1][0])
            x, y = self.point(at[1][1])
            (theirs if role in self.theirs else ours).append(Placement(role, x, y))
        if "leadPlayer" in kw:
            self.player(kw["leadPlayer"])
        chosen = None
        for t in self.items(kw["transitions"], "transitions"):
            tp = self.form(t, "a transition")
            if tp[0] in ("nextStep", "finish"):
                chosen = (t, tp)
                break
            if tp[0] != "abort":
                raise self.error(t, f"unsupported transition ({_clip(tp[0])} ...): nextStep, finish or abort")
        if chosen is None:
            raise self.error(node, "a step needs a (nextStep :id N ...) or (finish ...) transition")
        t, tp = chosen
        finish = tp[0] == "finish"
        tkw = tp[2]
        if finish:
            self.expect(t, tp, ("condition", "directives"))
        else:
            self.expect(t, tp, ("id", "condition", "directives"), ("id",))
        behaviours = []
        for d in self.items(tkw["directives"], "directives") if "directives" in tkw else ():
            dp = self.form(d, "a directive (do :players ... :actions ...)")
            if dp[0] != "do":
                raise self.error(d, f"unsupported directive ({_clip(dp[0])} ...): only (do ...)")
            self.expect(d, dp, ("players", "actions"), ("players", "actions"))
            actions = self.items(dp[2]["actions"], "actions")
            if not actions:
                raise self.error(d, "(do ...) needs at least one action")
            for p in self.items(dp[2]["players"], "players"):
                behaviours.append(self.behaviour(actions[0], self.player(p)))
        return Step(
            self.integer(kw["id"]),
            self.number(kw["waitTime"]) if "waitTime" in kw else 0.0,
            self.number(kw["abortTime"]) if "abortTime" in kw else 0.0,
            tuple(ours),
            tuple(theirs),
            tuple(behaviours),
            None if finish else self.integer(tkw["id"]),
            self.condition(tkw["condition"]) if "condition" in tkw else TRUE,
        )

    def comment(self, node: _Node) -> str:
        if isinstance(node, _Atom):
            return node.text
        words = []
        for item in node.items:
            if not isinstance(item, _Atom):
                raise self.error(item, "a :comment is a string or a parenthesised run of words")
            words.append(item.text)
        return " ".join(words)

    def setplay(self, node: _Node) -> Setplay:
        parts = self.form(node, "(setplay ...)")
        name, _, kw = parts
        if name != "setplay":
            raise self.error(node, f"expected (setplay ...), got ({_clip(name)} ...)")
        allowed = ("name", "id", "invertible", "version", "comment", "parameters", "players", "abortCond", "steps")
        extra = ("playMode", "kind", "ball", "idea", "author")
        self.expect(node, parts, allowed + extra, ("name", "players", "steps"))
        if "parameters" in kw and self.items(kw["parameters"], "parameters"):
            raise self.error(kw["parameters"], "set-play :parameters are not supported")
        if "id" in kw:
            self.integer(kw["id"])
        self.ours, self.theirs, self.declaring = [], [], True
        for p in self.items(kw["players"], "players"):
            self.player(p)
        self.declaring = False
        abort = self.condition(kw["abortCond"]) if "abortCond" in kw else _FALSE
        steps = tuple(self.step(s) for s in self.items(kw["steps"], "steps", LIMITS["steps"]))
        if "ball" in kw:
            ball = self.point(kw["ball"])
        else:
            first = steps[0].ours if steps else ()
            place = next((p for p in first if self.ours and p.role == self.ours[0]), first[0] if first else None)
            if place is None:
                raise self.error(node, "the first step places none of our players: give the ball, :ball (pt ...)")
            ball = (place.x, place.y)
        text = lambda key, default="": self.word(kw[key], f"a {key}") if key in kw else default
        return Setplay(
            name=self.word(kw["name"], "a set-play name"),
            play_mode=self.mode(kw["playMode"]) if "playMode" in kw else "play_on",
            kind=text("kind", "offensive"),
            ball=ball,
            our_players=tuple(self.ours),
            their_players=tuple(self.theirs),
            abort=abort,
            steps=steps,
            invertible=self.boolean(kw["invertible"]) if "invertible" in kw else True,
            idea=text("idea"),
            author=text("author"),
            comment=self.comment(kw["comment"]) if "comment" in kw else "",
        )


def _parse_sexprs(text: str, source: str | None, limit: int, one: bool) -> list[Setplay]:
    if not isinstance(text, str):
        raise SetplayError("", f"s-expression text must be a str, got {type(text).__name__}", source)
    if len(text) > limit:
        raise SetplayError("", f"{len(text)} characters, more than the limit of {limit}", source)
    reader = _SexpReader(text.removeprefix("\ufeff"), source)
    forms = reader.parse()
    if not forms:
        raise SetplayError("", "no (setplay ...) in the text", source)
    if len(forms) > MAX_SETPLAYS:
        raise SetplayError("", f"more than {MAX_SETPLAYS} set plays", source)
    if one and len(forms) != 1:
        message = f"the text holds {len(forms)} forms, not one (setplay ...); read several with read_setplays"
        raise SetplayError("", message, source)
    out = []
    for i, form in enumerate(forms):
        sp = reader.setplay(form)
        try:
            out.append(check_setplay(sp))
        except SetplayError as err:
            raise _resourced(err, source, f"setplays[{i}]" if len(forms) > 1 else "") from None
    return out


def parse_sexprs(text: str, source: str | None = None) -> list[Setplay]:
    """The set plays of an FCPortugal s-expression text holding one or more ``(setplay ...)``."""
    return _parse_sexprs(text, source, MAX_FILE_BYTES, one=False)


def parse_sexpr(text: str, source: str | None = None) -> Setplay:
    """The set play of an FCPortugal s-expression text holding exactly one ``(setplay ...)``."""
    return _parse_sexprs(text, source, MAX_FILE_BYTES, one=True)[0]


# -- JSON Schema: the one description of the format's structure ------------------------------------------
# The schema is built here from language.py's vocabulary and limits; setplay.schema.json is its text
# (a test asserts the file equals schema_text()). The reader checks a set play's structure against
# this same dict, through _compile below, which implements exactly the keywords the schema uses
# with JSON Schema 2020-12's meaning (the tests check it against the jsonschema package case by
# case); what a schema cannot say (roles that exist, the step chain, condition depth) is
# check_setplay's.
def zone_names() -> list[str]:
    """Every name a region's ``zone`` may take: what :meth:`~.language.Region.named` accepts."""
    h, v = HORIZONTAL_ZONES, VERTICAL_ZONES
    return ["field", *AREAS, *h, *v, *(f"{a}/{b}" for a in h for b in v), *(f"{b}/{a}" for a in h for b in v)]


def _build_schema() -> dict[str, Any]:
    c, t, n, players = LIMITS["coordinate"], LIMITS["time"], _NAME, LIMITS["players"]
    ref = lambda name: {"$ref": f"#/$defs/{name}"}
    number = lambda lo, hi: {"type": "number", "minimum": lo, "maximum": hi}
    coordinate = number(-c, c)
    # "not": {"pattern": "[...]"} rather than "pattern": "^[^...]*$": Python's "$" also matches
    # before a final newline, so the anchored form would let "name\n" through
    printable = {"not": {"pattern": f"[{UNPRINTABLE}]"}}  # no control characters
    text = lambda limit: {"type": "string", "maxLength": limit, **printable}
    word = lambda title, values: {**text(n), "title": title, "enum": list(values)}
    leaf_fields = {
        "role": ref("role"),
        "target": {**text(n), "description": '"us", "them" or one of our roles'},
        "region": ref("region"),
        "value": {**number(0, t), "description": "seconds since the step began"},
        "mode": word("play mode", PLAY_MODES),
    }

    def variant(title: str, key: str, value: str | list[str], props: dict[str, Any], required: list[str]):
        """One kind of a condition or behaviour, chosen by the value of ``key``."""
        match = {"const": value} if isinstance(value, str) else {"enum": value}
        then = {"title": title, "additionalProperties": False, "required": required, "properties": props}
        return {"if": {"properties": {key: match}}, "then": then}

    children = lambda low, high: {
        "type": "array",
        "title": "a list of conditions" if high > 1 else "a list of one condition",
        "maxItems": high,
        "minItems": low,
        "items": ref("condition"),
    }
    conditions = [
        variant("an 'and' or 'or' condition", "op", ["and", "or"],
                {"op": {}, "children": children(2, LIMITS["condition_nodes"])}, ["op", "children"]),
        variant("a 'not' condition", "op", "not", {"op": {}, "children": children(1, 1)}, ["op", "children"]),
    ]  # fmt: skip
    for leaf, fields in CONDITION_LEAVES.items():
        props = {"op": {}, **{f: leaf_fields[f] for f in fields}}
        conditions.append(variant(f"a {leaf!r} condition", "op", leaf, props, ["op", *fields]))
    behaviours = []
    for action, needs in ACTIONS.items():
        props = {"role": {}, "action": {}}
        required = ["role", "action"]
        either = []
        for need in needs:
            names = need.split("|")
            for name in names:
                props[name] = ref("point") if name == "point" else ref("role")
            if len(names) == 1:
                required.append(names[0])
            else:
                either = [{"required": [name]} for name in names]
        behaviours.append(variant(f"a {action!r} behaviour", "action", action, props, required))
        if either:
            behaviours[-1]["then"]["oneOf"] = either
    roles = lambda low: {
        "type": "array",
        "title": "a list of role names",
        "maxItems": players,
        "minItems": low,
        "uniqueItems": True,
        "items": ref("role"),
    }
    ops = [*CONDITION_OPS, *CONDITION_LEAVES]
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "urn:soccerzoo:setplay:1",
        "title": "a set play",
        "description": (
            "One SoccerZoo set play (soccerzoo.envs.full_match.setplays.files), generated from the "
            "set-play language; SoccerZoo's reader checks these same rules. Team frame: metres, attacking +x. "
            "The reader also checks what a schema cannot: roles exist, steps chain without cycles, "
            f"conditions at most {LIMITS['condition_depth']} levels and {LIMITS['condition_nodes']} nodes."
        ),
        "type": "object",
        "additionalProperties": False,
        "required": ["format", "version", *_SETPLAY_REQUIRED],
        "properties": {
            "format": {"const": FORMAT},
            "version": {"const": VERSION},
            "name": {**text(n), "minLength": 1},
            "play_mode": word("play mode", PLAY_MODES),
            "kind": word("kind", KINDS),
            "ball": ref("point"),
            "invertible": {"type": "boolean", "default": True},
            "idea": {**text(n), "default": ""},
            "author": {**text(n), "default": ""},
            "comment": {**text(_COMMENT), "not": {"pattern": f"[{UNPRINTABLE_IN_TEXT}]"}, "default": ""},
            "our_players": roles(1),
            "their_players": {**roles(0), "default": []},
            "abort": {**ref("condition"), "default": {"op": "false"}},
            "steps": {
                "type": "array",
                "title": "a list of steps",
                "maxItems": LIMITS["steps"],
                "minItems": 1,
                "items": ref("step"),
            },  # fmt: skip
        },
        "$defs": {
            "role": {
                "type": "string",
                "title": "a role name (a letter or _, then letters, digits or _, at most 32 in all)",
                "maxLength": n,
                **printable,
                "pattern": ROLE_PATTERN.pattern,
                "allOf": [{"not": {"enum": ["us", "them"]}}],
            },
            "point": {
                "type": "array",
                "title": "a pair [x, y] of numbers",
                "minItems": 2,
                "maxItems": 2,
                "prefixItems": [coordinate, coordinate],
                "description": "[x, y], metres",
            },
            "region": {
                "type": "object",
                "title": "a region",
                "additionalProperties": False,
                "minProperties": 1,
                "properties": {
                    "zone": word("zone", zone_names()),
                    "box": {
                        "type": "array",
                        "title": "[x_min, x_max, y_min, y_max]",
                        "minItems": 4,
                        "maxItems": 4,
                        "prefixItems": [coordinate] * 4,
                        "description": "[x_min, x_max, y_min, y_max], metres",
                    },
                },
            },
            "condition": {
                "type": "object",
                "title": "a condition",
                "required": ["op"],
                "properties": {"op": word("condition", ops)},
                "allOf": conditions,
            },
            "placement": {
                "type": "object",
                "title": "a placement",
                "additionalProperties": False,
                "required": ["role", "x", "y"],
                "properties": {"role": ref("role"), "x": coordinate, "y": coordinate},
            },
            "behaviour": {
                "type": "object",
                "title": "a behaviour",
                "required": ["role", "action"],
                "properties": {"role": ref("role"), "action": word("behaviour", ACTIONS)},
                "allOf": behaviours,
            },
            "step": {
                "type": "object",
                "title": "a step",
                "additionalProperties": False,
                "required": list(_STEP_REQUIRED),
                "properties": {
                    "id": {"type": "integer", "minimum": 0, "maximum": 9999},
                    "wait_time": number(0, t),
                    "abort_time": {**number(0, t), "description": "seconds; 0: no limit"},
                    "ours": {
                        "type": "array",
                        "title": "a list of placements",
                        "maxItems": players,
                        "minItems": 1,
                        "items": ref("placement"),
                    },  # fmt: skip
                    "theirs": {
                        "type": "array",
                        "title": "a list of placements",
                        "maxItems": players,
                        "items": ref("placement"),
                        "default": [],
                    },  # fmt: skip
                    "behaviours": {
                        "type": "array",
                        "title": "a list of behaviours",
                        "maxItems": players,
                        "items": ref("behaviour"),
                    },  # fmt: skip
                    "next_step": {"type": ["integer", "null"], "minimum": 0, "maximum": 9999, "default": None},
                    "condition": {**ref("condition"), "default": {"op": "true"}},
                },
            },
        },
    }


SCHEMA: dict[str, Any] = _build_schema()


def schema_text() -> str:
    """The text of ``setplay.schema.json``: :data:`SCHEMA` as JSON, indented, with a final newline."""
    return json.dumps(SCHEMA, indent=2) + "\n"


def write_schema(path: str | os.PathLike[str] = SCHEMA_PATH) -> None:
    """(Re)write the schema file from :data:`SCHEMA`."""
    atomic_write_text(path, schema_text())


# -- the schema, compiled to checks ------------------------------------------------------------------------
class _Fail(Exception):
    """The first place a value breaks the schema: the failing ``keyword`` of the (sub)schema
    ``schema`` on ``instance``; ``path`` is filled in reverse while the checks unwind."""

    def __init__(self, keyword: str, schema: dict[str, Any], instance: Any):
        super().__init__(keyword)
        self.keyword, self.schema, self.instance = keyword, schema, instance
        self.path: list[str | int] = []


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_integer(v: Any) -> bool:  # JSON Schema's: 1.0 is the integer 1
    return (isinstance(v, int) and not isinstance(v, bool)) or (isinstance(v, float) and v.is_integer())


_TYPES = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "number": _is_number,
    "integer": _is_integer,
    "boolean": lambda v: isinstance(v, bool),
    "null": lambda v: v is None,
}
_ANNOTATIONS = frozenset({"$schema", "$id", "$defs", "$comment", "title", "description", "default", "then"})


def _json_equal(a: Any, b: Any) -> bool:
    """JSON equality as JSON Schema's ``const`` and ``enum`` use it: ``true != 1``, ``1 == 1.0``."""
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_json_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_json_equal(a[k], b[k]) for k in a)
    return _is_number(a) and _is_number(b) and a == b or (a is None and b is None)


class _Compiler:
    """Turns a schema (the subset of JSON Schema 2020-12 that :data:`SCHEMA` uses) into a function
    that returns ``None`` for a valid value and raises :class:`_Fail` at the first keyword it breaks,
    in the order the schema lists them (as the jsonschema package reports its first error). A
    keyword it does not implement is refused when compiling, so the schema cannot grow one that
    the reader would silently skip."""

    def __init__(self, root: dict[str, Any]):
        self.root = root
        self.refs: dict[str, Any] = {}

    def ref(self, target: str):
        if target not in self.refs:
            if not target.startswith("#/$defs/"):
                raise ValueError(f"unsupported $ref {target!r}")
            cell: list[Any] = []
            self.refs[target] = lambda v: cell[0](v)
            cell.append(self.compile(self.root["$defs"][target[len("#/$defs/") :]]))
        return self.refs[target]

    def compile(self, schema: dict[str, Any]):
        checks = [self.keyword(schema, k, v) for k, v in schema.items() if k not in _ANNOTATIONS]
        leaf = self.leaf(schema)
        if leaf is not None and len(checks) > 1:  # one test for the usual, valid value; the checks in order otherwise

            def fused(v: Any) -> None:
                if not leaf(v):
                    for c in checks:
                        c(v)

            return fused
        shape = self.shape(schema)
        if shape is not None:  # an object's keys tested at once; then only the checks that descend
            descend = [c for (k, _), c in zip(((k, v) for k, v in schema.items() if k not in _ANNOTATIONS), checks)
                       if k in ("properties", "allOf", "$ref", "items", "prefixItems")]  # fmt: skip

            def shaped(v: Any) -> None:
                for c in descend if shape(v) else checks:
                    c(v)

            return shaped
        if "then" in schema and "if" not in schema:
            raise ValueError("'then' without 'if'")
        if not checks:
            return lambda v: None
        if len(checks) == 1:
            return checks[0]

        def check(v: Any) -> None:
            for c in checks:
                c(v)

        return check

    def valid(self, schema: dict[str, Any]):
        """A test ``value -> bool`` of ``schema``; without exceptions for the simple schemas that
        ``not`` and ``if`` take here (a pattern, an enum, a const under properties)."""
        simple = self.simple(schema)
        if simple is not None:
            return simple
        check = self.compile(schema)

        def is_valid(v: Any) -> bool:
            try:
                check(v)
            except _Fail:
                return False
            return True

        return is_valid

    def simple(self, schema: dict[str, Any]):
        """``valid(schema)`` without exceptions, or ``None`` when ``schema`` is not one of the simple forms."""
        if schema.keys() == {"pattern"}:
            search = re.compile(schema["pattern"]).search
            return lambda v: not isinstance(v, str) or search(v) is not None
        if schema.keys() == {"enum"} and all(isinstance(e, str) for e in schema["enum"]):
            strings = frozenset(schema["enum"])
            return lambda v: isinstance(v, str) and v in strings
        if schema.keys() == {"const"} and isinstance(schema["const"], str):
            const = schema["const"]
            return lambda v: isinstance(v, str) and v == const
        if schema.keys() == {"properties"} and len(schema["properties"]) == 1:
            ((key, sub),) = schema["properties"].items()
            test = self.simple(sub)
            if test is not None:
                return lambda v: not isinstance(v, dict) or key not in v or test(v[key])
        return None

    def leaf(self, schema: dict[str, Any]):
        """One test ``value -> bool`` of a schema of a number or a string (its type, bounds, length,
        enum and a ``not`` pattern), or ``None`` for other schemas."""
        keys = schema.keys() - _ANNOTATIONS
        kind = schema.get("type")
        if kind == "number" and keys <= {"type", "minimum", "maximum"}:
            lo, hi = schema.get("minimum", -math.inf), schema.get("maximum", math.inf)
            return lambda v: (type(v) is float or type(v) is int) and lo <= v <= hi
        if kind == "string" and keys == {"type", "maxLength", "not", "pattern", "allOf"}:  # a role
            bad = schema["not"].get("pattern") if schema["not"].keys() == {"pattern"} else None
            reserved = [sub.get("not", {}).get("enum") for sub in schema["allOf"]]
            if bad is None or len(reserved) != 1 or not reserved[0] or set(schema["allOf"][0]) != {"not"}:
                return None
            search, match, high = re.compile(bad).search, re.compile(schema["pattern"]).search, schema["maxLength"]
            taken = frozenset(reserved[0])
            return lambda v: (type(v) is str and len(v) <= high and search(v) is None and match(v) is not None
                              and v not in taken)  # fmt: skip
        if kind == "string" and keys <= {"type", "maxLength", "minLength", "not", "enum"}:
            bad = self.simple(schema["not"]) if "not" in schema else None
            if "not" in schema and (bad is None or schema["not"].keys() != {"pattern"}):
                return None
            search = re.compile(schema["not"]["pattern"]).search if "not" in schema else None
            low, high = schema.get("minLength", 0), schema.get("maxLength", math.inf)
            strings = frozenset(schema["enum"]) if "enum" in schema else None
            if strings is not None and not all(isinstance(e, str) for e in schema["enum"]):
                return None
            return lambda v: (
                type(v) is str
                and low <= len(v) <= high
                and (search is None or search(v) is None)
                and (strings is None or v in strings)
            )
        return None

    def shape(self, schema: dict[str, Any]):
        """For an object's schema (type, additionalProperties: false, required, minProperties, and
        keywords that descend), one test that its keys are right, or ``None`` for other schemas."""
        keys = schema.keys() - _ANNOTATIONS
        if schema.get("type") == "array" and keys <= {"type", "minItems", "maxItems", "uniqueItems", "items",
                                                      "prefixItems"}:  # fmt: skip
            low, high, unique = schema.get("minItems", 0), schema.get("maxItems", math.inf), schema.get("uniqueItems")
            return lambda v: type(v) is list and low <= len(v) <= high and (
                not unique or (all(type(e) is str for e in v) and len(set(v)) == len(v)))  # fmt: skip
        if schema.get("type") != "object" or not keys <= {"type", "additionalProperties", "required",
                                                           "minProperties", "properties", "allOf"}:  # fmt: skip
            return None
        known = frozenset(schema.get("properties", ())) if schema.get("additionalProperties") is False else None
        required = frozenset(schema.get("required", ()))
        least = schema.get("minProperties", 0)
        return lambda v: (
            type(v) is dict or isinstance(v, dict)) and (known is None or known.issuperset(v)) and required.issubset(
            v) and len(v) >= least  # fmt: skip

    def dispatch(self, branches: list[dict[str, Any]]):
        """``allOf`` of ``if {properties: {KEY: {const or enum of strings}}} then ...``, the way a
        condition's ``op`` or a behaviour's ``action`` picks its fields: a look-up of the value's
        ``KEY`` instead of trying each ``if`` (the same result; ``None`` for any other ``allOf``)."""
        table: dict[str, list[Any]] = {}
        keys = set()
        for b in branches:
            if b.keys() != {"if", "then"} or b["if"].keys() != {"properties"} or len(b["if"]["properties"]) != 1:
                return None
            ((key, match),) = b["if"]["properties"].items()
            values = [match["const"]] if match.keys() == {"const"} else None
            values = match["enum"] if match.keys() == {"enum"} else values
            if not values or not all(isinstance(e, str) for e in values):
                return None
            keys.add(key)
            then = self.compile(b["then"])
            for e in values:
                table.setdefault(e, []).append(then)
        if len(keys) != 1:
            return None
        (key,) = keys
        generic = self.keyword({"allOf": branches}, "allOf", branches, fast=False)
        none: list[Any] = []

        def pick(v: Any) -> None:
            if isinstance(v, dict) and isinstance(v.get(key), str):  # every if fails but those of v[key]
                for then in table.get(v[key], none):
                    then(v)
            else:
                generic(v)

        return pick

    def keyword(self, s: dict[str, Any], k: str, x: Any, fast: bool = True):  # noqa: C901 - one branch per keyword
        def fail(v: Any):
            raise _Fail(k, s, v)

        if k == "$ref":
            return self.ref(x)
        if k == "type":
            types = [x] if isinstance(x, str) else list(x)
            classes = {"object": dict, "array": list, "string": str, "null": type(None)}
            if len(types) == 1 and types[0] in classes:
                cls = classes[types[0]]
                return lambda v: None if isinstance(v, cls) else fail(v)
            tests = [_TYPES[t] for t in types]
            return lambda v: None if any(t(v) for t in tests) else fail(v)
        if k == "const":
            return lambda v: None if _json_equal(v, x) else fail(v)
        if k == "enum":
            if all(isinstance(e, str) for e in x):
                strings = frozenset(x)
                return lambda v: None if isinstance(v, str) and v in strings else fail(v)
            return lambda v: None if any(_json_equal(v, e) for e in x) else fail(v)
        if k in ("minimum", "maximum"):
            below = k == "minimum"
            return lambda v: fail(v) if _is_number(v) and (v < x if below else v > x) else None
        if k in ("minLength", "maxLength", "minItems", "maxItems", "minProperties"):
            kind = {"L": str, "I": list, "P": dict}[k[3]]
            low = k.startswith("min")
            return lambda v: fail(v) if isinstance(v, kind) and (len(v) < x if low else len(v) > x) else None
        if k == "pattern":
            search = re.compile(x).search
            return lambda v: fail(v) if isinstance(v, str) and not search(v) else None
        if k == "uniqueItems":

            def unique(v: Any) -> None:
                if x and isinstance(v, list):
                    if all(isinstance(e, str) for e in v):
                        if len(set(v)) != len(v):
                            fail(v)
                    elif any(_json_equal(a, b) for i, a in enumerate(v) for b in v[i + 1 :]):
                        fail(v)

            return unique
        if k == "required":
            return lambda v: fail(v) if isinstance(v, dict) and any(r not in v for r in x) else None
        if k == "additionalProperties":
            if x is not False:
                raise ValueError("only additionalProperties: false is supported")
            known = frozenset(s.get("properties", ()))
            return lambda v: fail(v) if isinstance(v, dict) and any(key not in known for key in v) else None
        if k == "properties":
            props = [(name, self.compile(sub)) for name, sub in x.items()]

            def properties(v: Any) -> None:
                if isinstance(v, dict):
                    for name, check in props:
                        if name in v:
                            try:
                                check(v[name])
                            except _Fail as err:
                                err.path.append(name)
                                raise

            return properties
        if k in ("items", "prefixItems"):
            if k == "items" and x is False:
                raise ValueError("items: false is not supported (use maxItems)")
            checks = [self.compile(sub) for sub in x] if k == "prefixItems" else None
            start = len(s.get("prefixItems", ())) if k == "items" else 0
            each = self.compile(x) if k == "items" else None

            def items(v: Any) -> None:
                if isinstance(v, list):
                    for i in range(start, len(v) if checks is None else min(len(v), len(checks))):
                        try:
                            (each if checks is None else checks[i])(v[i])
                        except _Fail as err:
                            err.path.append(i)
                            raise

            return items
        if k == "allOf":
            picked = self.dispatch(x) if fast else None
            if picked is not None:
                return picked
            subs = [self.compile(sub) for sub in x]

            def all_of(v: Any) -> None:
                for sub in subs:
                    sub(v)

            return all_of
        if k == "oneOf":
            subs = [self.valid(sub) for sub in x]
            return lambda v: None if sum(sub(v) for sub in subs) == 1 else fail(v)
        if k == "not":
            sub = self.valid(x)
            return lambda v: fail(v) if sub(v) else None
        if k == "if":
            test, then = self.valid(x), self.compile(s.get("then", {}))
            return lambda v: then(v) if test(v) else None
        raise ValueError(f"the set-play schema compiler does not implement {k!r}")


_CHECKS: dict[str, Any] = {}  # compiled once, at the first read


def _structure_check(entry: bool = False):
    """The compiled check of :data:`SCHEMA` (``entry``: of a library entry, which may leave out
    ``format`` and ``version``)."""
    key = "entry" if entry else "file"
    if key not in _CHECKS:
        schema = SCHEMA
        if entry:
            schema = {**SCHEMA, "required": [r for r in SCHEMA["required"] if r not in ("format", "version")]}
        _CHECKS[key] = _Compiler(SCHEMA).compile(schema)
    return _CHECKS[key]


def schema_error(value: Any, entry: bool = False) -> tuple[tuple[str | int, ...], str] | None:
    """``(path, keyword)`` of the first place ``value`` breaks :data:`SCHEMA`, or ``None`` if it
    follows it (the path as a tuple of keys and indices; for tests against other validators)."""
    try:
        _structure_check(entry)(value)
    except _Fail as err:
        return tuple(reversed(err.path)), err.keyword
    return None


_TYPE_WORDS = {"object": "an object {...}", "array": "a list [...]", "string": "a string", "number": "a number",
               "integer": "an integer", "boolean": "true or false", "null": "null"}  # fmt: skip


def _where(path: Sequence[str | int]) -> str:
    where = ""
    for p in path:
        where = f"{where}[{p}]" if isinstance(p, int) else _join(where, _clip(p))
    return where


def _schema_message(err: _Fail, path: list[str | int]) -> SetplayError:  # noqa: C901 - one message per keyword
    """The :class:`SetplayError` for the first place a value breaks the schema, worded as the
    reader's other errors (the place, then what is wrong and what was expected)."""
    k, s, v = err.keyword, err.schema, err.instance
    where, title = _where(path), s.get("title")
    key = path[-1] if path and isinstance(path[-1], str) else ""
    if k == "type":
        types = [s["type"]] if isinstance(s["type"], str) else s["type"]
        if "array" in types and s.get("minItems") == s.get("maxItems") and title:  # a pair, a box
            return SetplayError(where, f"must be {title}, got {_show(v)}")
        of = f" ({title})" if title and "object" in types else ""
        return SetplayError(where, f"must be {' or '.join(_TYPE_WORDS[t] for t in types)}{of}, got {_show(v)}")
    if k in ("minItems", "maxItems") and s.get("minItems") == s.get("maxItems") and title:
        return SetplayError(where, f"must be {title}, got {_show(v)}")
    if k == "maxItems":
        return SetplayError(where, f"has {len(v)} items, more than the limit of {s[k]}")
    if k == "minItems":
        return SetplayError(where, f"has {len(v)} items, fewer than the {s[k]} needed")
    if k == "maxLength":
        return SetplayError(where, f"is {len(v)} characters long, more than the limit of {s[k]}")
    if k == "minLength":
        return SetplayError(where, "must not be empty")
    if k == "required":
        missing = next(r for r in s["required"] if r not in v)
        return SetplayError(where, f"missing key {missing!r} ({title or 'the object'} needs {list(s['required'])})")
    if k == "additionalProperties":
        extra = next(key for key in v if key not in s.get("properties", {}))
        known = list(s.get("properties", {}))
        return SetplayError(_join(where, _clip(extra)), f"unknown key; the keys of {title or 'the object'} are {known}")
    if k == "minProperties":
        return SetplayError(where, f"{title or 'the object'} needs one of {list(s.get('properties', {}))}")
    if k == "const":
        if key == "format":
            library = v == LIBRARY_FORMAT
            hint = " (a library: read it with read_setplays)" if library else f" (or {LIBRARY_FORMAT!r} at the top)"
            return SetplayError(where, f"must be {s[k]!r}{hint}, got {_show(v)}")
        if key == "version":
            return SetplayError(where, f"this SoccerZoo reads version {s[k]}, got {_show(v)}")
        return SetplayError(where, f"must be {s[k]!r}, got {_show(v)}")
    if k == "enum":
        if title == "zone":
            try:
                Region.named(v)
            except SetplayError as bad:
                return SetplayError(where, bad.message)
        if title in ("condition", "behaviour", "play mode"):
            return SetplayError(where, f"unknown {title} {excerpt(v)}; known: {s[k]}")
        return SetplayError(where, f"must be one of {s[k]}, got {_show(v)}")
    if k == "not":
        pattern = s["not"].get("pattern")
        if pattern is not None:
            bad = re.search(pattern, v)
            code = f"U+{ord(bad.group()):04X}"
            return SetplayError(where, f"holds a control character ({code}) at position {bad.start()}: {excerpt(v)}")
        return SetplayError(where, f"{excerpt(v)} is not allowed here")
    if k == "allOf":  # not reached: allOf reports its subschema's keyword
        return SetplayError(where, f"must be {title}, got {_show(v)}")
    if k == "pattern":
        return SetplayError(where, f"must be {title or 'matching ' + s[k]}, got {_show(v)}")
    if k in ("minimum", "maximum"):
        lo, hi = s.get("minimum", "-inf"), s.get("maximum", "inf")
        if "integer" in (s.get("type") or ()):
            return SetplayError(where, f"must be an integer in {lo}..{hi}, got {_show(v)}")
        return SetplayError(where, f"must be a number in [{lo:g}, {hi:g}], got {_show(v)}")
    if k == "uniqueItems":
        return SetplayError(where, f"a role is named twice: {excerpt(v)}")
    if k == "oneOf":
        names = [n for sub in s["oneOf"] for n in sub.get("required", ())]
        return SetplayError(where, f"{title or 'the object'} needs exactly one of {names}")
    return SetplayError(where, f"does not follow the schema ({k}), got {_show(v)}")  # pragma: no cover


def _check_structure(value: Any, entry: bool = False) -> None:
    """:class:`SetplayError` at the first place ``value`` breaks :data:`SCHEMA`."""
    try:
        _structure_check(entry)(value)
    except _Fail as err:
        raise _schema_message(err, list(reversed(err.path))) from None


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m soccerzoo.envs.full_match.setplays.files [--write-schema] [PATH ...]``: check
    set-play files or folders (exit status 1 on the first bad one), or rewrite the schema file."""
    parser = argparse.ArgumentParser(description="Check SoccerZoo set-play files, or rewrite setplay.schema.json.")
    parser.add_argument("paths", nargs="*", help="set-play files or folders to check")
    parser.add_argument("--write-schema", action="store_true", help=f"rewrite {SCHEMA_PATH.name} from SCHEMA")
    options = parser.parse_args(argv)
    if options.write_schema:
        write_schema()
        print(f"wrote {SCHEMA_PATH}")
    for path in options.paths:
        try:
            setplays = read_setplays(path)
        except SetplayError as err:
            print(err, file=sys.stderr)
            return 1
        print(f"{path}: {len(setplays)} set play(s), ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
