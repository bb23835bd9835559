# The documentation site: `mkdocs build --strict` (pip install -e ".[docs]"), or `mkdocs serve`.
# Pages that come from the code (environment docstrings, the CLI's --help, committed benchmark
# output, the READMEs and leaderboard tables) are filled in at build time by docs/hooks.py.
site_name: SoccerZoo
site_description: Robot-soccer environments for multi-agent RL in the PettingZoo Parallel API, with batched torch simulators, baselines and leaderboards.
site_author: SoccerZoo developers
copyright: Copyright &copy; 2026 SoccerZoo developers (MIT licence)
docs_dir: docs
site_dir: build/site  # build/ is git-ignored
strict: true

theme:
  name: material
  font: false  # no Google Fonts: the site loads nothing from elsewhere
  features:
    - navigation.sections
    - content.code.copy

hooks:
  - docs/hooks.py

exclude_docs: |
  *.py

markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight:
      use_pygments: true

plugins:
  - search

validation:
  omitted_files: info
  absolute_links: warn
  unrecognized_links: warn

nav:
  - Home: index.md
  - Environments:
      - vsss_v0: environments/vsss_v0.md
      - corner_kick_v0: environments/corner_kick_v0.md
      - full_match_v0: environments/full_match_v0.md
      - "full_match_v0: set-play selection": environments/full_match_v0_setplay.md
      - Gymnasium ids: environments/gymnasium.md
  - Baselines: baselines.md
  - Leaderboard:
      - Smoke suite: leaderboard/README.md
  - Command line: cli.md
  - Measured performance: performance.md
