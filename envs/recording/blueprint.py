"""The default layout of a SoccerZoo recording in the rerun viewer.

The field in 3-D on the left; on the right the rewards, reward terms and rule events as time
series (tabs), the match status and the event log; the time panel on the ``sim_time``
timeline. A recording carries it as its application's default blueprint, so the viewer opens
laid out without the user arranging anything (the viewer's "reset blueprint" brings it back).
"""

from __future__ import annotations

from typing import Any

from .recorder import TIMELINE, import_rerun

__all__ = ["default_blueprint"]


def default_blueprint(title: str = "SoccerZoo") -> Any:
    """A ``rerun.blueprint.Blueprint``: field view, time series, status and event log."""
    import_rerun()
    import rerun.blueprint as rrb

    series = rrb.Tabs(
        rrb.TimeSeriesView(origin="rewards", name="rewards"),
        rrb.TimeSeriesView(origin="reward_terms", name="reward terms"),
        rrb.TimeSeriesView(origin="markers", name="rule events"),
        rrb.TimeSeriesView(origin="match/attack_direction", name="attack direction"),
    )
    side = rrb.Vertical(
        series,
        rrb.TextDocumentView(origin="match/status", name="status"),
        rrb.TextLogView(origin="events", name="event log"),
        row_shares=[3, 1, 2],
    )
    return rrb.Blueprint(
        rrb.Horizontal(rrb.Spatial3DView(origin="field", name=title), side, column_shares=[3, 2]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=TIMELINE, state="collapsed"),
        auto_views=False,
    )
