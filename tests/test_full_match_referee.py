"""The full match's referee: each rule of ``envs/full_match/referee.py`` from a constructed state.

States are built by resetting a :class:`FullMatchSimulation` and editing ``sim.state`` (views of its
arrays); the rules are then applied through :func:`referee_cycle` (or one rule function), called on
each world as plain Python. Coordinates are in the simulation frame: the left team (players 0-10)
attacks ``+x``, the right team (11-21) ``-x``; players 0 and 11 are the goalkeepers. Values are the
league's (FACTS.md part A). The batch tests also step worlds together through the compiled loop of
``envs/full_match/cycle.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerzoo.envs.full_match import cycle as C
from soccerzoo.envs.full_match import referee
from soccerzoo.envs.full_match.config import KICK_OFF_FORMATION, FullMatchConfig, PlayMode
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import EVENTS, IT_DRIBBLE, IT_TH, IT_TX, IT_TY, N_EVENTS, P_H, P_X, P_Y

CFG = FullMatchConfig(controlled=())
R = 0.042  # ball radius
PM = PlayMode
LEFT_SET_PLAYS = (PM.KICK_IN_LEFT, PM.CORNER_KICK_LEFT, PM.FREE_KICK_LEFT)


def make(b=1, mode=PM.PLAY_ON, ball=(0.0, 0.0), z=R, mode_time=5.0, time=100.0, last_team=0.0):
    """A simulation of ``b`` worlds, all in ``mode`` with the ball at ``ball`` (also the set-play spot)."""
    sim = FullMatchSimulation(CFG, b)
    sim.seed(0)
    sim.reset()
    s = sim.state
    s.mode[:] = int(mode)
    s.mode_time[:] = mode_time
    set_clock(s, time)
    s.bx[:], s.by[:], s.bz[:] = ball[0], ball[1], z
    s.spot_x[:], s.spot_y[:] = ball
    s.last_team[:] = last_team
    return sim


def set_clock(s, seconds, w=slice(None)):
    """Set the match clock (and its cycle counter, where the state keeps one)."""
    s.time[w] = seconds
    if hasattr(s, "play_cycles"):
        s.play_cycles[w] = round(seconds / 0.02)


def cycle(sim, *touchers):
    """One referee cycle of every world; ``touchers`` per world (default: nobody touched). Returns
    ``(scored, events)``: ``(B,)`` goals (+1 left, -1 right) and each event's ``(B,)`` counts this cycle."""
    b = sim.num_worlds
    toucher = touchers if touchers else [-1] * b
    fp, ip = sim.params.fp, sim.params.ip
    events = np.zeros((b, N_EVENTS))
    scored = np.array([referee.referee_cycle(sim.players, sim.ball, sim.match, fp, ip, w, int(toucher[w]), events)
                       for w in range(b)])  # fmt: skip
    return scored, {name: events[:, e] for e, name in enumerate(EVENTS)}


def check_events(sim, events, w=0, **expected):
    """This cycle's events in world ``w`` are ``expected`` (others 0), both returned and counted in ``s.events``
    (the state's counters start at 0 after reset)."""
    for name in EVENTS:
        want = expected.get(name, 0)
        assert float(np.asarray(events[name] + np.zeros(sim.num_worlds))[w]) == want, name
        assert float(sim.state.events[name][w]) == want, name


def mode(sim, w=0):
    return PM(int(sim.state.mode[w]))


def ball(sim, w=0):
    s = sim.state
    return float(s.bx[w]), float(s.by[w])


def place(sim, p, x, y, w=0):
    sim.state.x[p, w], sim.state.y[p, w] = x, y


def pos(sim, p, w=0):
    return float(sim.state.x[p, w]), float(sim.state.y[p, w])


# -- goals ------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "bx, by, bz, scorer",
    [
        (15.05, 0.0, R, 1),
        (15.05, 1.04, R, 1),
        (15.3, -1.04, 0.79, 1),
        (-15.05, 0.5, 0.3, -1),
        (-15.2, -1.04, R, -1),
    ],
)
def test_goal_between_posts_under_bar(bx, by, bz, scorer):
    """A ball wholly over the line, between the posts and under the bar is a goal: score and mode update."""
    sim = make(ball=(bx, by), z=bz, last_team=float(scorer))
    scored, events = cycle(sim)
    s = sim.state
    assert float(scored[0]) == scorer
    assert (int(s.score_left[0]), int(s.score_right[0])) == ((1, 0) if scorer > 0 else (0, 1))
    assert mode(sim) == (PM.GOAL_LEFT if scorer > 0 else PM.GOAL_RIGHT)
    assert float(s.mode_time[0]) == 0.0
    check_events(sim, events, goal=1)


@pytest.mark.parametrize(
    "bx, by, bz, last_team, want_mode",
    [
        (15.05, 1.06, R, 1.0, PM.GOAL_KICK_RIGHT),  # outside the post, attacker last
        (15.05, -1.06, R, -1.0, PM.CORNER_KICK_LEFT),  # outside the post, defender last
        (15.05, 0.0, 0.81, 1.0, PM.GOAL_KICK_RIGHT),  # over the bar
        (-15.05, 1.2, R, -1.0, PM.GOAL_KICK_LEFT),
        (-15.05, 0.3, 0.85, 1.0, PM.CORNER_KICK_RIGHT),
    ],
)
def test_no_goal_outside_posts_or_over_bar(bx, by, bz, last_team, want_mode):
    """Wide of the posts or over the bar the ball is out over the goal line, not a goal."""
    sim = make(ball=(bx, by), z=bz, last_team=last_team)
    scored, events = cycle(sim)
    assert float(scored[0]) == 0.0
    assert int(sim.state.score_left[0]) == int(sim.state.score_right[0]) == 0
    assert mode(sim) == want_mode
    corner = want_mode in (PM.CORNER_KICK_LEFT, PM.CORNER_KICK_RIGHT)
    check_events(sim, events, corner_kick=int(corner), goal_kick=int(not corner))


@pytest.mark.parametrize("bx, by", [(15.04, 0.0), (-15.04, 0.5), (15.0, 9.0), (3.0, 10.04), (-3.0, -10.04)])
def test_ball_on_a_line_is_in_play(bx, by):
    """The ball is out only once it is wholly over a line (centre beyond the line + radius)."""
    sim = make(ball=(bx, by), last_team=1.0)
    scored, events = cycle(sim)
    assert float(scored[0]) == 0.0
    assert mode(sim) == PM.PLAY_ON
    assert ball(sim) == (bx, by)
    check_events(sim, events)


def test_goal_not_counted_twice():
    """While the mode is Goal the ball stays in the goal but no further goal is counted."""
    sim = make(ball=(15.1, 0.2))
    cycle(sim)
    for _ in range(20):
        scored, events = cycle(sim)
        assert float(scored[0]) == 0.0
        assert float(events["goal"][0]) == 0.0
    s = sim.state
    assert int(s.score_left[0]) == 1 and int(s.score_right[0]) == 0
    assert float(s.events["goal"][0]) == 1.0
    assert mode(sim) == PM.GOAL_LEFT


@pytest.mark.parametrize("scorer", [1, -1])
def test_kick_off_after_goal_pause(scorer):
    """3 s (150 cycles) after a goal the conceding team kicks off from the kick-off formation, ball at the centre."""
    sim = make(ball=(15.1 * scorer, 0.2), last_team=float(scorer))
    cycle(sim)
    goal_mode = PM.GOAL_LEFT if scorer > 0 else PM.GOAL_RIGHT
    assert mode(sim) == goal_mode
    n = 0
    while mode(sim) == goal_mode and n < 500:
        scored, events = cycle(sim)
        n += 1
    assert n == 150
    assert float(events["kick_off"][0]) == 1.0
    assert mode(sim) == (PM.KICK_OFF_RIGHT if scorer > 0 else PM.KICK_OFF_LEFT)
    s = sim.state
    assert ball(sim) == (0.0, 0.0) and float(s.bz[0]) == R
    assert (int(s.score_left[0]), int(s.score_right[0])) == ((1, 0) if scorer > 0 else (0, 1))
    assert int(s.last_player[0]) == -1 and float(s.last_team[0]) == 0.0
    kicking = range(11, 22) if scorer > 0 else range(11)
    sign = -1.0 if scorer > 0 else 1.0  # the right team's formation is the left's turned
    for p in kicking:
        fx, fy = KICK_OFF_FORMATION[p % 11]
        assert pos(sim, p) == pytest.approx((sign * fx, sign * fy))
    for p in set(range(22)) - set(kicking):
        x, y = pos(sim, p)
        assert x * -sign <= 0.0  # own half
        assert math.hypot(x, y) >= 2.0  # outside the centre circle


# -- indirect set plays -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("end", [1, -1])
def test_indirect_ball_into_goal_is_goal_kick(end):
    """Straight into the goal from an indirect set play: no goal, a goal kick for the defenders."""
    sim = make(ball=(15.1 * end, 0.3), z=0.2, last_team=float(end))
    sim.state.indirect[:] = 1.0
    sim.state.taker[:] = 9 if end > 0 else 20
    scored, events = cycle(sim)
    s = sim.state
    assert float(scored[0]) == 0.0
    assert int(s.score_left[0]) == int(s.score_right[0]) == 0
    assert mode(sim) == (PM.GOAL_KICK_RIGHT if end > 0 else PM.GOAL_KICK_LEFT)
    assert ball(sim) == (14.0 * end, 0.0)
    assert float(s.indirect[0]) == 0.0 and int(s.taker[0]) == -1
    check_events(sim, events, no_goal_indirect=1, goal_kick=1)


# -- out of play ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "bx, by, last_team, want_mode",
    [
        (3.0, 10.1, 1.0, PM.KICK_IN_RIGHT),
        (3.0, 10.1, -1.0, PM.KICK_IN_LEFT),
        (-7.5, -10.2, -1.0, PM.KICK_IN_LEFT),
        (-7.5, -10.2, 1.0, PM.KICK_IN_RIGHT),
    ],
)
def test_kick_in(bx, by, last_team, want_mode):
    """Over a touch line: kick-in for the team that did not touch last, on the touch line where the ball left."""
    sim = make(ball=(bx, by), last_team=last_team)
    s = sim.state
    s.bvx[:], s.bvy[:], s.bz[:] = 1.0, 2.0, 0.3
    scored, events = cycle(sim)
    assert mode(sim) == want_mode
    assert ball(sim) == pytest.approx((bx, math.copysign(9.958, by)))
    assert (float(s.spot_x[0]), float(s.spot_y[0])) == pytest.approx((bx, math.copysign(9.958, by)))
    assert float(s.bz[0]) == R and float(s.bvx[0]) == float(s.bvy[0]) == 0.0
    assert float(s.mode_time[0]) == 0.0 and int(s.taker[0]) == -1
    check_events(sim, events, kick_in=1)


@pytest.mark.parametrize("side", [1.0, -1.0])
@pytest.mark.parametrize(
    "end, last_team, want_mode",
    [
        (1, -1.0, PM.CORNER_KICK_LEFT),  # right team defends +x and touched last
        (1, 1.0, PM.GOAL_KICK_RIGHT),  # the left attacker touched last
        (-1, 1.0, PM.CORNER_KICK_RIGHT),  # left team defends -x and touched last
        (-1, -1.0, PM.GOAL_KICK_LEFT),
    ],
)
def test_goal_line_corner_or_goal_kick(end, last_team, want_mode, side):
    """Over a goal line (not a goal): corner at (+-14.958, +-5.483) after a defender, goal kick at (+-14, 0)
    after an attacker."""
    sim = make(ball=(15.1 * end, 4.0 * side), last_team=last_team)
    scored, events = cycle(sim)
    assert float(scored[0]) == 0.0
    assert mode(sim) == want_mode
    if want_mode in (PM.CORNER_KICK_LEFT, PM.CORNER_KICK_RIGHT):
        assert ball(sim) == pytest.approx((14.958 * end, 5.483 * side))
        check_events(sim, events, corner_kick=1)
    else:
        assert ball(sim) == pytest.approx((14.0 * end, 0.0))
        check_events(sim, events, goal_kick=1)


# -- kick-off ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kick_off_mode, taker", [(PM.KICK_OFF_LEFT, 9), (PM.KICK_OFF_RIGHT, 20)])
def test_kick_off_taken_by_kicking_team(kick_off_mode, taker):
    """The kicking team's touch starts play: PlayOn, the taker recorded, indirect until someone else touches."""
    sim = make(mode=kick_off_mode, mode_time=0.5)
    scored, events = cycle(sim, taker)
    s = sim.state
    assert mode(sim) == PM.PLAY_ON
    assert int(s.taker[0]) == taker and float(s.indirect[0]) == 1.0
    assert int(s.last_player[0]) == taker and float(s.last_team[0]) == (1.0 if taker < 11 else -1.0)
    check_events(sim, events)


def test_kick_off_touched_by_other_team_plays_on_direct():
    """A touch by the team that does not kick off plays on with no taker and no indirect flag."""
    sim = make(mode=PM.KICK_OFF_LEFT, mode_time=0.5)
    cycle(sim, 20)
    s = sim.state
    assert mode(sim) == PM.PLAY_ON
    assert int(s.taker[0]) == -1 and float(s.indirect[0]) == 0.0
    assert float(s.last_team[0]) == -1.0


def test_kick_off_keeps_players_in_own_half_and_out_of_circle():
    """At a kick-off everybody is kept in their own half and the other team outside the 2 m circle."""
    sim = make(mode=PM.KICK_OFF_LEFT, mode_time=0.5)
    place(sim, 7, 2.0, 4.0)  # kicking team, opponents' half
    place(sim, 19, -3.0, 5.0)  # other team, opponents' half, far from the circle
    place(sim, 20, 0.5, 0.8)  # other team, inside the circle
    place(sim, 8, 0.6, -0.3)  # kicking team inside the circle, in the wrong half
    place(sim, 9, -0.3, 0.1)  # kicking team inside the circle: allowed
    cycle(sim)
    assert pos(sim, 7) == (0.0, 4.0)
    assert pos(sim, 19) == (0.0, 5.0)
    x, y = pos(sim, 20)
    assert x >= 0.0 and math.hypot(x, y) >= 2.0
    assert pos(sim, 8) == (0.0, -0.3)
    assert pos(sim, 9) == (-0.3, 0.1)
    for p in range(22):
        x, _ = pos(sim, p)
        assert (x <= 0.0) if p < 11 else (x >= 0.0)


@pytest.mark.parametrize("kick_off_mode, player, start", [(PM.KICK_OFF_LEFT, 15, (-2.5, 1.0)),
                                                          (PM.KICK_OFF_RIGHT, 4, (2.5, -1.0))])  # fmt: skip
def test_kick_off_wrong_half_player_not_put_into_circle(kick_off_mode, player, start):
    """A non-kicking player outside the circle but in the wrong half ends in its own half *and* outside the circle."""
    sim = make(mode=kick_off_mode, mode_time=0.5)
    place(sim, player, *start)
    cycle(sim)
    x, y = pos(sim, player)
    assert (x >= 0.0) if player >= 11 else (x <= 0.0)
    assert math.hypot(x, y) >= 2.0


def test_kick_off_ball_is_not_pinned():
    """The kick-off's ball is not held at the centre."""
    sim = make(mode=PM.KICK_OFF_LEFT, mode_time=0.2)
    sim.state.bx[:], sim.state.bvx[:] = 0.3, 1.0
    cycle(sim)
    assert ball(sim) == (0.3, 0.0) and float(sim.state.bvx[0]) == 1.0


# -- set-play clearance and the pinned ball ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "set_play, spot",
    [
        (PM.KICK_IN_LEFT, (3.0, 9.958)),
        (PM.CORNER_KICK_LEFT, (14.958, 5.483)),
        (PM.FREE_KICK_LEFT, (2.0, -3.0)),
        (PM.KICK_IN_RIGHT, (-4.0, -9.958)),
        (PM.CORNER_KICK_RIGHT, (-14.958, -5.483)),
        (PM.FREE_KICK_RIGHT, (5.0, 1.0)),
    ],
)
def test_set_play_moves_close_opponents_to_2_5_m(set_play, spot):
    """Opponents closer than 2 m to a set play's ball are moved to 2.5 m (same direction); teammates and
    opponents farther than 2 m stay."""
    sim = make(mode=set_play, ball=spot, mode_time=0.5)
    left = set_play in LEFT_SET_PLAYS
    opp, far_opp, mate = (16, 17, 5) if left else (5, 6, 16)
    bx, by = spot
    ux, uy = -bx / math.hypot(bx, by), -by / math.hypot(bx, by)  # toward the centre of the pitch
    place(sim, opp, bx + 1.0 * ux, by + 1.0 * uy)
    place(sim, mate, bx + 1.0 * uy, by - 1.0 * ux)
    place(sim, far_opp, bx + 2.2 * ux + 0.3 * uy, by + 2.2 * uy - 0.3 * ux)
    mate_at, far_at = pos(sim, mate), pos(sim, far_opp)
    cycle(sim)
    assert pos(sim, opp) == pytest.approx((bx + 2.5 * ux, by + 2.5 * uy))
    assert pos(sim, mate) == mate_at
    assert pos(sim, far_opp) == far_at
    for p in range(11, 22) if left else range(11):
        assert math.hypot(pos(sim, p)[0] - bx, pos(sim, p)[1] - by) >= 2.0 - 1e-9
    assert mode(sim) == set_play


@pytest.mark.parametrize("end", [1, -1])
def test_goal_kick_moves_opponents_out_of_the_area(end):
    """At a goal kick the opponents are moved out of the kicking team's penalty area; the kicking team stays."""
    gk_mode = PM.GOAL_KICK_RIGHT if end > 0 else PM.GOAL_KICK_LEFT
    sim = make(mode=gk_mode, ball=(14.0 * end, 0.0), mode_time=0.5)
    opp_a, opp_b, mate = (8, 9, 12) if end > 0 else (19, 20, 1)
    place(sim, opp_a, 13.5 * end, -2.9)  # in the area, 2.9 m from the ball
    place(sim, opp_b, 14.0 * end, 1.0)  # in the area and close to the ball
    place(sim, mate, 13.8 * end, 2.0)
    cycle(sim)
    assert pos(sim, opp_a) == pytest.approx((12.7 * end, -2.9))
    x, y = pos(sim, opp_b)
    assert abs(x) < 13.2 and math.hypot(x - 14.0 * end, y) >= 2.0
    assert pos(sim, mate) == (13.8 * end, 2.0)
    assert mode(sim) == gk_mode


@pytest.mark.parametrize(
    "set_play, spot, moved",
    [
        (PM.KICK_IN_LEFT, (3.0, 9.958), (3.5, 9.0)),
        (PM.CORNER_KICK_RIGHT, (-14.958, -5.483), (-14.0, -5.0)),
        (PM.GOAL_KICK_LEFT, (-14.0, 0.0), (-13.5, 0.5)),
        (PM.FREE_KICK_RIGHT, (2.0, 2.0), (2.5, 2.0)),
    ],
)
def test_ball_pinned_for_first_second(set_play, spot, moved):
    """In a set play's first second the ball is held at the spot (velocity zeroed); after it, it is free."""
    sim = make(mode=set_play, ball=moved, mode_time=0.5)
    s = sim.state
    s.spot_x[:], s.spot_y[:] = spot
    s.bvx[:], s.bvy[:], s.bz[:] = 1.0, -1.0, 0.1
    cycle(sim)
    assert ball(sim) == spot and float(s.bz[0]) == R
    assert float(s.bvx[0]) == float(s.bvy[0]) == 0.0
    assert mode(sim) == set_play

    sim = make(mode=set_play, ball=moved, mode_time=1.2)
    s = sim.state
    s.spot_x[:], s.spot_y[:] = spot
    s.bvx[:] = 1.0
    cycle(sim)
    assert ball(sim) == moved and float(s.bvx[0]) == 1.0
    assert mode(sim) == set_play


def test_ball_free_only_after_pin():
    """``ball_free``: play on and unpinned set plays are free; a pinned set play, Goal and BeforeKickOff are not."""
    sim = make(b=6)
    s = sim.state
    s.mode[:] = [PM.PLAY_ON, PM.KICK_IN_LEFT, PM.KICK_IN_LEFT, PM.KICK_OFF_RIGHT, PM.GOAL_LEFT, PM.BEFORE_KICK_OFF]
    s.mode_time[:] = [0.1, 0.5, 1.5, 0.1, 5.0, 5.0]
    free = [referee.ball_free(sim.match, sim.params.fp, w) for w in range(sim.num_worlds)]
    assert list(free) == [1.0, 0.0, 1.0, 1.0, 0.0, 0.0]


# -- the taker's second touch -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "taker, at, want_mode, spot",
    [
        (5, (2.0, 3.0), PM.FREE_KICK_RIGHT, (2.0, 3.0)),
        (5, (14.0, 1.0), PM.FREE_KICK_RIGHT, (13.2, 3.0)),  # inside the right team's area
        (5, (-14.5, -0.5), PM.FREE_KICK_RIGHT, (-13.2, -3.0)),  # inside the taker's own area
        (15, (-5.0, -8.0), PM.FREE_KICK_LEFT, (-5.0, -8.0)),
        (15, (-14.5, -2.0), PM.FREE_KICK_LEFT, (-13.2, -3.0)),
    ],
)
def test_taker_second_touch_gives_free_kick(taker, at, want_mode, spot):
    """The set-play taker touching again before anyone else (after the 0.3 s contact): free kick to the other
    team where the ball is, from the area's corner if the ball is in a penalty area."""
    sim = make(ball=at, mode_time=0.5, last_team=1.0 if taker < 11 else -1.0)
    s = sim.state
    s.taker[:], s.indirect[:] = taker, 1.0
    s.spot_x[:], s.spot_y[:] = 0.0, 0.0
    scored, events = cycle(sim, taker)
    assert mode(sim) == want_mode
    assert ball(sim) == pytest.approx(spot)
    assert (float(s.spot_x[0]), float(s.spot_y[0])) == pytest.approx(spot)
    assert int(s.taker[0]) == -1
    assert float(s.mode_time[0]) == 0.0
    check_events(sim, events, free_kick=1)


def test_taker_touches_within_one_kick_are_no_foul():
    """Within 0.3 s of the set play the taker's touches are the same kick: no free kick."""
    sim = make(mode_time=0.2, ball=(1.0, 1.0))
    sim.state.taker[:], sim.state.indirect[:] = 5, 1.0
    scored, events = cycle(sim, 5)
    assert mode(sim) == PM.PLAY_ON
    assert int(sim.state.taker[0]) == 5 and float(sim.state.indirect[0]) == 1.0
    check_events(sim, events)


@pytest.mark.parametrize("other", [6, 14])
def test_other_touch_clears_taker_and_indirect(other):
    """A touch by anyone but the taker ends the taker's ban and the indirect kick."""
    sim = make(mode_time=0.5, ball=(1.0, 1.0))
    sim.state.taker[:], sim.state.indirect[:] = 5, 1.0
    cycle(sim, other)
    s = sim.state
    assert int(s.taker[0]) == -1 and float(s.indirect[0]) == 0.0
    assert int(s.last_player[0]) == other
    scored, events = cycle(sim, 5)
    assert mode(sim) == PM.PLAY_ON
    assert float(s.events["free_kick"][0]) == 0.0


def test_goal_kick_plays_on_only_when_ball_leaves_area():
    """A taken goal kick stays a goal kick while the ball is in the area and plays on once it leaves it;
    the taker's next touch is then a double touch."""
    sim = make(mode=PM.GOAL_KICK_RIGHT, ball=(14.0, 0.0), mode_time=1.5)
    s = sim.state
    cycle(sim, 11)
    assert mode(sim) == PM.GOAL_KICK_RIGHT and int(s.taker[0]) == 11
    assert float(s.indirect[0]) == 0.0  # a goal kick is direct
    s.bx[:] = 13.5  # still in the area
    cycle(sim)
    assert mode(sim) == PM.GOAL_KICK_RIGHT
    s.bx[:] = 13.1  # out of it
    cycle(sim)
    assert mode(sim) == PM.PLAY_ON and int(s.taker[0]) == 11
    assert float(s.mode_time[0]) == 0.0
    for _ in range(20):
        cycle(sim)
    cycle(sim, 11)
    assert mode(sim) == PM.FREE_KICK_LEFT
    assert float(s.events["free_kick"][0]) == 1.0


def test_no_own_goal_straight_from_goal_kick():
    """A goal kick the taker sends straight into its own goal (nobody else touched) is no goal."""
    sim = make(mode=PM.GOAL_KICK_LEFT, ball=(-15.1, 0.3), z=0.1, mode_time=2.0, last_team=1.0)
    sim.state.taker[:] = 0
    scored, events = cycle(sim)
    assert float(scored[0]) == 0.0
    assert int(sim.state.score_right[0]) == 0
    # the other team gets a corner at that end, on the side the ball went in
    assert int(sim.state.mode[0]) == PM.CORNER_KICK_RIGHT
    assert (float(sim.state.bx[0]), float(sim.state.by[0])) == pytest.approx((-14.958, 5.483))
    assert float(events["no_goal_own"][0]) == 1.0 and float(events["corner_kick"][0]) == 1.0


# -- illegal defence --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("team", [1, -1])
def test_fourth_player_in_own_area_moved_out(team):
    """With the goalkeeper and two field players in their own area, a third field player entering is moved
    0.4 m beyond the area's front line (x = -+12.8)."""
    sim = make(ball=(0.0, 0.0))
    s = sim.state
    base = 0 if team > 0 else 11
    keeper, a, b, c = base, base + 2, base + 3, base + 1
    place(sim, keeper, -14.2 * team, 0.0)
    place(sim, a, -14.0 * team, 1.0)
    place(sim, b, -14.0 * team, -1.0)
    place(sim, c, -13.5 * team, -2.5)
    s.in_area[[keeper, a, b], 0] = 1.0
    scored, events = cycle(sim)
    assert pos(sim, c) == pytest.approx((-12.8 * team, -2.5))
    assert pos(sim, a) == (-14.0 * team, 1.0) and pos(sim, b) == (-14.0 * team, -1.0)
    assert pos(sim, keeper) == (-14.2 * team, 0.0)
    assert float(s.in_area[c, 0]) == 0.0
    check_events(sim, events, illegal_defence=1)


def test_three_players_in_own_area_allowed():
    """Three players (goalkeeper included) in their own area are allowed, whoever entered last."""
    sim = make()
    place(sim, 0, -14.2, 0.0)
    place(sim, 2, -14.0, 1.0)
    place(sim, 3, -13.5, -2.5)  # just entered
    sim.state.in_area[[0, 2], 0] = 1.0
    scored, events = cycle(sim)
    assert pos(sim, 3) == (-13.5, -2.5)
    check_events(sim, events)


def test_goalkeeper_entering_as_fourth_moves_a_field_player():
    """Three field players in the area and the goalkeeper entering: one field player is moved out."""
    sim = make()
    for p, y in ((1, -2.0), (2, 0.5), (3, 2.0)):
        place(sim, p, -14.0, y)
    place(sim, 0, -14.5, 0.0)
    sim.state.in_area[[1, 2, 3], 0] = 1.0
    cycle(sim)
    inside = [p for p in range(11) if -15.0 <= pos(sim, p)[0] <= -13.2 and abs(pos(sim, p)[1]) <= 3.0]
    assert 0 in inside and len(inside) == 3


# -- drop ball, fallen players ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "set_play, spot",
    [(PM.KICK_IN_LEFT, (3.0, 9.958)), (PM.GOAL_KICK_RIGHT, (14.0, 0.0)), (PM.KICK_OFF_RIGHT, (0.0, 0.0))],
)
def test_drop_ball_after_15_s_without_touch(set_play, spot):
    """A set play nobody takes within 15 s is dropped where it is: play on."""
    sim = make(mode=set_play, ball=spot, mode_time=14.9)
    cycle(sim)
    assert mode(sim) == set_play
    sim.state.mode_time[:] = 14.99
    scored, events = cycle(sim)
    assert mode(sim) == PM.PLAY_ON
    assert ball(sim) == spot
    assert int(sim.state.taker[0]) == -1 and float(sim.state.indirect[0]) == 0.0
    check_events(sim, events, drop_ball=1)


@pytest.mark.parametrize(
    "player, down_time, ball_y, beamed",
    [
        (3, 15.02, 2.0, (-1.8, -10.5)),  # left field player, unum 4: x = -0.6 (7 - 4)
        (14, 15.5, -3.0, (1.8, 10.5)),  # right field player, unum 4
        (9, 20.0, 0.5, (1.8, -10.5)),  # unum 10: x = -0.6 (7 - 10)
        (0, 30.02, -1.0, (-3.6, 10.5)),  # left goalkeeper after 30 s
        (11, 31.0, 1.0, (3.6, -10.5)),
    ],
)
def test_fallen_foul_beams_player_off_pitch(player, down_time, ball_y, beamed):
    """A field player lying over 15 s (goalkeeper 30 s) is beamed off the pitch (|y| = 10.5, away from the ball)
    and stands up."""
    sim = make(ball=(0.0, ball_y))
    s = sim.state
    s.down[player, 0], s.down_time[player, 0] = 1.0, down_time
    s.vx[player, 0] = 0.3
    other = 12 if player == 11 else 11
    s.down[other, 0], s.down_time[other, 0] = 1.0, 5.0  # another player lying, not for long
    scored, events = cycle(sim)
    assert float(s.down_time[other, 0]) == 5.0 and float(s.down[other, 0]) == 1.0
    assert pos(sim, player) == pytest.approx(beamed)
    assert float(s.down[player, 0]) == float(s.down_time[player, 0]) == float(s.vx[player, 0]) == 0.0
    check_events(sim, events, fallen_foul=1)


@pytest.mark.parametrize("player, down_time", [(3, 14.0), (14, 14.99), (0, 20.0), (11, 29.9)])
def test_lying_shorter_is_no_foul(player, down_time):
    """14 s for a field player, or under 30 s for a goalkeeper, is not a foul."""
    sim = make(ball=(0.0, 2.0))
    s = sim.state
    at = pos(sim, player)
    s.down[player, 0], s.down_time[player, 0] = 1.0, down_time
    scored, events = cycle(sim)
    assert pos(sim, player) == at
    assert float(s.down_time[player, 0]) == down_time
    check_events(sim, events)


# -- time -------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("first", [1.0, -1.0])
def test_half_time(first):
    """At half_time_s the second half begins with a kick-off by the team that did not kick off first."""
    sim = make(time=CFG.half_time_s - 0.1)
    s = sim.state
    s.first_kick_off[:] = first
    cycle(sim)
    assert mode(sim) == PM.PLAY_ON and float(s.second_half[0]) == 0.0
    set_clock(s, CFG.half_time_s - 0.02)
    s.bx[:], s.by[:] = 5.0, 3.0
    scored, events = cycle(sim)
    assert float(s.second_half[0]) == 1.0
    assert mode(sim) == (PM.KICK_OFF_RIGHT if first > 0 else PM.KICK_OFF_LEFT)
    assert ball(sim) == (0.0, 0.0)
    taker = 20 if first > 0 else 9
    assert pos(sim, taker) == pytest.approx((0.35, 0.0) if first > 0 else (-0.35, 0.0))
    check_events(sim, events, half_time=1, kick_off=1)
    scored, events = cycle(sim)  # only once
    assert float(s.events["half_time"][0]) == 1.0 and float(s.second_half[0]) == 1.0


def test_game_over_after_second_half():
    """At 2 x half_time_s the game is over, once; the clock stops."""
    sim = make(time=2 * CFG.half_time_s - 0.02)
    s = sim.state
    s.second_half[:] = 1.0
    scored, events = cycle(sim)
    assert mode(sim) == PM.GAME_OVER
    check_events(sim, events, game_over=1)
    t = float(s.time[0])
    for _ in range(3):
        cycle(sim)
    assert mode(sim) == PM.GAME_OVER and float(s.time[0]) == t
    assert float(s.events["game_over"][0]) == 1.0


def test_events_accumulate_in_state():
    """``s.events`` adds up each cycle's events: two kick-ins and a goal."""
    sim = make(ball=(3.0, 10.1), last_team=1.0)
    cycle(sim)
    sim.state.mode[:], sim.state.bx[:], sim.state.by[:] = int(PM.PLAY_ON), -2.0, -10.2
    cycle(sim)
    sim.state.mode[:], sim.state.bx[:], sim.state.by[:] = int(PM.PLAY_ON), 15.2, 0.0
    cycle(sim)
    ev = sim.state.events
    assert float(ev["kick_in"][0]) == 2.0 and float(ev["goal"][0]) == 1.0
    assert sum(float(v[0]) for v in ev.values()) == 3.0


# -- batched correctness ----------------------------------------------------------------------------------------


def _goal(s, w):
    s.bx[w], s.by[w] = 15.1, 0.2


def _kick_in(s, w):
    s.by[w] = 10.2


def _corner(s, w):
    s.bx[w], s.by[w], s.last_team[w] = -15.1, -4.0, 1.0


def _indirect(s, w):
    s.bx[w], s.by[w], s.indirect[w] = -15.1, 0.0, 1.0


def _double_touch(s, w):
    s.taker[w] = 5
    return 5


def _kick_off_touch(s, w):
    s.mode[w], s.bx[w], s.by[w] = int(PM.KICK_OFF_LEFT), 0.0, 0.0
    return 9


def _clearance(s, w):
    s.mode[w], s.mode_time[w], s.spot_x[w], s.spot_y[w] = int(PM.FREE_KICK_LEFT), 0.5, s.bx[w], s.by[w]
    s.x[16, w], s.y[16, w] = s.bx[w] + 0.5, s.by[w]


def _illegal_defence(s, w):
    s.x[[2, 3, 1], w], s.y[[2, 3, 1], w] = [-14.0, -14.0, -13.5], [1.0, -1.0, -2.5]
    s.in_area[[0, 2, 3], w] = 1.0


def _fallen(s, w):
    s.down_time[6, w], s.down[6, w] = 16.0, 1.0


def _drop_ball(s, w):
    s.mode[w], s.mode_time[w], s.spot_x[w], s.spot_y[w] = int(PM.KICK_IN_RIGHT), 14.99, s.bx[w], s.by[w]


def _half_time(s, w):
    set_clock(s, CFG.half_time_s - 0.02, w)


def _goal_pause_over(s, w):
    s.mode[w], s.mode_time[w], s.bx[w] = int(PM.GOAL_LEFT), 2.99, 15.2


def _pinned(s, w):
    s.mode[w], s.mode_time[w], s.spot_x[w], s.spot_y[w] = int(PM.CORNER_KICK_LEFT), 0.4, 14.958, 5.483


TOUCH_SCENARIOS = (_double_touch, _kick_off_touch)


SCENARIOS = (_goal, _kick_in, _corner, _indirect, _double_touch, _kick_off_touch, _clearance, _illegal_defence, _fallen,
             _drop_ball, _half_time, _goal_pause_over, _pinned)  # fmt: skip
# the rule calls of a cycle, which the ball's and players' motion before the referee cannot change
DECISIONS = ("mode", "taker", "indirect", "last_team", "last_player", "score_left", "score_right", "second_half")
SEED = 3


def batch(scenario, meets):
    """B=3 worlds where world 1 meets ``scenario``'s rule if ``meets`` (for a touch rule its state is set up
    either way and only the touch depends on ``meets``). Returns the simulation, the touchers per world
    and the toucher the scenario names (None for the other rules)."""
    sim = make(b=3, mode_time=0.5, last_team=-1.0)
    s = sim.state
    s.bx[:], s.by[:] = [-4.0, 3.0, 6.0], [2.0, -1.5, 0.5]
    s.bvx[:] = [0.5, -0.2, 1.0]
    s.down[4], s.down_time[4] = [1.0, 0.5, 2.0], [3.0, 5.0, 14.0]  # lying, not for long
    s.taker[[0, 2]] = [7, 16]  # takers that do not touch: no double touch there
    s.indirect[[0, 2]] = 1.0
    s.x[5, [0, 2]], s.y[5, [0, 2]] = -13.6, 2.8  # just entered its own area, with only the keeper: legal
    toucher, got = [-1, -1, -1], None
    if meets or scenario in TOUCH_SCENARIOS:
        got = scenario(s, 1)
        toucher[1] = got if meets and got is not None else -1
    return sim, toucher, got


def world_fields(sim, w):
    """World ``w``'s state by field name (the events as one array), and its intents."""
    out = sim.state.world(w)
    out["events"] = np.array([out["events"][e] for e in EVENTS])
    out["intents"] = sim.intents[w].copy()
    return out


def assert_only_world_1_differs(ref, sim):
    """Worlds 0 and 2 of ``sim`` equal ``ref``'s exactly, field by field; world 1 does not."""
    for w in (0, 2):
        mine, theirs = world_fields(sim, w), world_fields(ref, w)
        for name in mine:
            assert np.array_equal(mine[name], theirs[name]), (name, w)
    mine, theirs = world_fields(sim, 1), world_fields(ref, 1)
    assert any(not np.array_equal(mine[name], theirs[name]) for name in mine)


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda f: f.__name__.strip("_"))
def test_batched_rule_acts_only_in_its_world(scenario):
    """B=3 worlds where only world 1 meets a rule's condition: worlds 0 and 2 end exactly as in a run where no
    world meets it (for a touch rule: the same state without the touch), and world 1 does not."""
    runs = []
    for meets in (False, True):
        sim, toucher, _ = batch(scenario, meets)
        cycle(sim, *toucher)
        runs.append(sim)
    assert_only_world_1_differs(*runs)


def stand_still(sim):
    """Every player's intent to stand where it is, in every world."""
    sim.intents[...] = 0.0
    sim.intents[:, :, IT_TX] = sim.players[:, :, P_X]
    sim.intents[:, :, IT_TY] = sim.players[:, :, P_Y]
    sim.intents[:, :, IT_TH] = sim.players[:, :, P_H]


def compiled_cycle(sim):
    """One cycle of every world after the decisions (physics, then the referee) through the compiled loop
    ``cycle.move_range``, with the argument types the simulation's set-play path passes. Returns the
    cycle's events ``(B, 13)``."""
    b = sim.num_worlds
    fp, ip, pp, kt, _ = sim.params.arrays()
    events = np.zeros((b, N_EVENTS), dtype=np.float32)
    C.move_range(sim.players, sim.intents, sim.ball, sim.match, sim.rng, sim.draws, sim.scratch, events, fp, ip, pp,
                 kt, np.zeros((b, 0, 1)), False, sim.trace, np.zeros(b), 0, b)  # fmt: skip
    return events


def alone(sim, w):
    """World ``w`` of ``sim`` (its state and random stream) as a simulation of one world."""
    one = FullMatchSimulation(sim.cfg, 1)
    for name in ("players", "intents", "ball", "match", "rng"):
        getattr(one, name)[0] = getattr(sim, name)[w]
    return one


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda f: f.__name__.strip("_"))
def test_batched_rule_in_the_compiled_loop_acts_only_in_its_world(scenario):
    """The same three worlds through one compiled cycle (the players standing still; a touch rule's touch made
    by the toucher dribbling a ball rolling away from it): each world ends exactly as when stepped alone from
    the same state and random stream; worlds 0 and 2 exactly as in the run where no world meets the rule, world
    1 not; and the compiled referee makes the same calls and counts the same events as the referee run as
    plain Python on the same state (the physics before it moves the ball a few millimetres)."""
    runs = []
    for meets in (False, True):
        sim, toucher, got = batch(scenario, meets)
        stand_still(sim)
        if got is not None:  # beside the ball, on the side it rolls away from, facing it
            s = sim.state
            s.x[got, 1], s.y[got, 1], s.h[got, 1] = s.bx[1] + 0.2, s.by[1], math.pi
            stand_still(sim)
            sim.intents[1, got, IT_DRIBBLE] = 1.0 if meets else 0.0
        sim.seed(SEED)
        python = make(b=3)
        for name in ("players", "intents", "ball", "match"):
            getattr(python, name)[...] = getattr(sim, name)
        singles = [alone(sim, w) for w in range(3)]
        events = compiled_cycle(sim)
        for w, one in enumerate(singles):
            one_events = compiled_cycle(one)
            assert np.array_equal(events[w], one_events[0]), w
            for name in ("players", "intents", "ball", "match", "rng"):
                assert np.array_equal(getattr(sim, name)[w], getattr(one, name)[0]), (name, w)
        _, python_events = cycle(python, *toucher)
        for e, name in enumerate(EVENTS):
            assert np.array_equal(events[:, e], python_events[name]), name
        for name in DECISIONS:
            assert np.array_equal(getattr(sim.state, name), getattr(python.state, name)), name
        runs.append(sim)
    assert_only_world_1_differs(*runs)
