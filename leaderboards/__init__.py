"""SoccerZoo's leaderboards: tracks, suites, the runner behind ``soccerzoo leaderboard``, result
files and the tables and plots made from them (see ``leaderboards/README.md`` for the tables).

| module | what it holds |
|---|---|
| `tracks.py` | the tracks: environment configuration and evaluation protocol |
| `suites.py` | smoke, standard and full: seeds and budgets |
| `results.py` | the result-file schema, its validator, atomic writing |
| `runner.py` | planning and running the runs (local processes or Ray tasks) |
| `tables.py`, `plots.py` | the markdown tables and PNG plots |
| `commands.py` | `soccerzoo leaderboard` |
"""
