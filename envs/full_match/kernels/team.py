"""The built-in team's decisions as kernel code (see :mod:`soccerzoo.envs.full_match.team`).

Everything is computed in the team's frame (attacking ``+x``): ``side`` is 0 for the left
team (rows 0-10, frame sign +1) and 1 for the right (rows 11-21, sign -1, the world turned by pi).
"""

from __future__ import annotations

from numba.extending import register_jitable

from .layout import B_X, B_Y, F_HALF_LENGTH, FORMATION_X, FORMATION_Y, M_LAST_TEAM, clip


@register_jitable
def side_sign(side):
    """The team frame's sign: +1.0 for side 0 (left), -1.0 for side 1 (right)."""
    return 1.0 - 2.0 * side


@register_jitable
def home(ball, match, fp, side, i, w):
    """Team-frame home position ``(x, y)`` of player ``i`` (0-10) of ``side`` in world ``w``: the
    formation shifted with the ball, forwards pushed toward the end line while the team has
    the ball, the keeper across from it on its goal line."""
    sg = side_sign(side)
    bx = ball[w, B_X] * sg
    by = ball[w, B_Y] * sg
    if i == 0:
        return -fp[F_HALF_LENGTH] + 0.5, clip(by * 0.35, -0.9, 0.9)
    shift = clip(bx, -10.0, 10.0) * 0.5 + 2.0
    hx = clip(FORMATION_X[i] + shift, -14.0, 13.0)
    hy = clip(FORMATION_Y[i] + by * 0.25, -9.0, 9.0)
    if i >= 8 and match[w, M_LAST_TEAM] * sg > 0.0:  # forwards push up while the team has the ball
        hx = max(hx, min(bx + 3.0, 12.0))
    return hx, hy
