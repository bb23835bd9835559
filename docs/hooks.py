"""MkDocs hooks: the pages' text that comes from the code and from committed files.

A page asks for generated text with a directive alone on its line:

* ``{{ docstring("soccerzoo.envs.vsss.vsss", picture="../images/vsss_v0.gif", alt="...") }}``: the
  module's docstring (read from its source file, so building imports nothing of SoccerZoo's
  simulators), with the picture inserted right after its first table (the PettingZoo standard
  table) and Sphinx cross-reference roles (``:mod:`x```) turned into inline code;
* ``{{ include("baselines/README.md") }}``: a file of the repository, links rewritten to stay
  inside the site (a link to a file the site does not carry becomes its path in code);
* ``{{ cli_help() }}``: ``--help`` of the ``soccerzoo`` command and of every subcommand, from
  ``soccerzoo.cli.build_parser()``;
* ``{{ benchmark_results("benchmark/results") }}``: every committed throughput JSON file of the
  folder (``throughput_*.json``) as tables, with the machine, date, commit and command that
  produced it;
* ``{{ levels_table("benchmark/results/full_match_levels.json") }}``: the built-in teams'
  measured strength (``benchmark.full_match_levels``) next to the seed's Table 1;
* ``{{ training_results("benchmark/results/training.json") }}``: the committed training
  benchmark (``benchmark.training``): frames/s and updates/s of every baseline row, its
  comparisons and scaling ratios, with the machine, date, commit and command.

The leaderboard's committed tables (``leaderboards/**/*.md`` and their plots) are added to the
site under ``leaderboard/`` as they are, so that their links between pages work; their links to
anything else (and a docstring's links to repository files) become the file's path in code.

An unknown directive, a module without a docstring or a missing file stops the build.
"""

from __future__ import annotations

import ast
import importlib
import json
import os
import posixpath
import re
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]  # the repository root: the soccerzoo package
LEADERBOARD_DIR = "leaderboard"  # where the leaderboard's tables go in the site

DIRECTIVE = re.compile(r"^\{\{\s*(\w+)\((.*)\)\s*\}\}\s*$", re.MULTILINE)
ROLE = re.compile(r":(?:py:)?(?:mod|class|meth|func|data|attr|obj|exc|const|ref):`(~?)([^`]+)`")
# code (fenced blocks, inline spans) is matched first so that links are looked for outside it only
LINK = re.compile(
    r"(?P<code>^```.*?^```|``.+?``|`[^`\n]+`)|(?P<label>!?\[[^\]\n]*\])\((?P<target>[^)\s]+)\)", re.S | re.M
)


# -- reading the code ----------------------------------------------------------------------------
def module_path(module: str) -> Path:
    """The source file of a ``soccerzoo.*`` module (the repository root is the package)."""
    parts = module.split(".")
    if parts[0] != "soccerzoo":
        raise ValueError(f"not a soccerzoo module: {module}")
    base = ROOT.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f"no source file for {module} (looked for {base}.py and {base}/__init__.py)")


def module_docstring(module: str) -> str:
    """``module.__doc__``, cleaned as ``inspect.cleandoc`` does: read from the source file where
    the docstring is a literal (no import, so no kernels compile), imported otherwise."""
    text = ast.get_docstring(ast.parse(module_path(module).read_text(encoding="utf-8")), clean=True)
    if not text:
        import inspect

        text = inspect.cleandoc(importlib.import_module(module).__doc__ or "")
    if not text:
        raise ValueError(f"{module} has no docstring")
    return text


def markdown_of_docstring(text: str) -> str:
    """A docstring as Markdown: Sphinx roles to inline code, reST's ``Text::`` to ``Text:``."""
    text = ROLE.sub(lambda m: f"`{m.group(2).split('.')[-1] if m.group(1) else m.group(2)}`", text)
    return re.sub(r"(\S)::\n\n", r"\1:\n\n", text)


def insert_after_first_table(text: str, block: str) -> str:
    """``block`` after the first Markdown table of ``text`` (at the end when there is none)."""
    lines = text.splitlines()
    start = next((i for i, line in enumerate(lines) if line.lstrip().startswith("|")), None)
    if start is None:
        return text.rstrip() + "\n\n" + block + "\n"
    end = start
    while end < len(lines) and lines[end].lstrip().startswith("|"):
        end += 1
    return "\n".join([*lines[:end], "", block, "", *lines[end:]]) + "\n"


def docstring(
    module: str, picture: str | None = None, alt: str = "", caption: str = "", _page: Any = None, _files: Any = None
) -> str:
    source = module_path(module).relative_to(ROOT).as_posix()
    text = markdown_of_docstring(module_docstring(module))
    if _page is not None:  # a docstring's links to repository files, as an included file's
        text = _rewrite_links(text, source, _page.file.src_uri, _files, missing_images="text")
    if picture:
        figure = f"![{alt or module}]({picture})"
        if caption:
            figure += f"\n\n*{caption}*"
        text = insert_after_first_table(text, figure)
    return text.rstrip() + f"\n\n---\n\n*This page is the docstring of `{module}` (`{source}`).*\n"


# -- repository files ------------------------------------------------------------------------------
def _rewrite_links(text: str, source: str, page_uri: str, files: Any, missing_images: str = "error") -> str:
    """Links of the repository file ``source`` as included in the page ``page_uri``: a target the
    site carries (a page or an image of the docs, or a leaderboard table) is linked relative to the
    page; anything else becomes its repository path in code (a missing image stops the build
    unless ``missing_images="text"``)."""

    def fix(match: re.Match[str]) -> str:
        if match.group("code"):
            return match.group(0)
        label, target = match.group("label"), match.group("target")
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            return match.group(0)  # a URL or an anchor of this page
        path, _, anchor = target.partition("#")
        repo_path = posixpath.normpath(posixpath.join(posixpath.dirname(source), path))
        candidates = [repo_path]
        if repo_path.startswith("leaderboards/"):
            candidates.append(LEADERBOARD_DIR + repo_path[len("leaderboards") :])
        if repo_path.startswith("docs/"):
            candidates.append(repo_path[len("docs/") :])
        for uri in candidates:
            if files is not None and files.get_file_from_path(uri) is not None:
                rel = posixpath.relpath(uri, posixpath.dirname(page_uri) or ".")
                return f"{label}({rel}{'#' + anchor if anchor else ''})"
        if label.startswith("!") and missing_images == "error":
            raise FileNotFoundError(f"{source} shows {target}, which the site does not carry")
        return f"{label.lstrip('!')[1:-1]} (`{repo_path}`)"

    return LINK.sub(fix, text)


def include(path: str, shift_headings: int = 0, _page: Any = None, _files: Any = None) -> str:
    file = ROOT / path
    if not file.is_file():
        raise FileNotFoundError(f"include: no file {path}")
    text = file.read_text(encoding="utf-8")
    if shift_headings:
        text = re.sub(r"^(#+) ", lambda m: "#" * (len(m.group(1)) + shift_headings) + " ", text, flags=re.M)
    return _rewrite_links(text, path, _page.file.src_uri, _files)


# -- the command line ------------------------------------------------------------------------------
def _subcommands(parser: Any, prefix: str) -> list[tuple[str, Any]]:
    import argparse

    found = [(prefix, parser)]
    for action in parser._actions:  # argparse keeps its subparsers here, there is no public accessor
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                found.extend(_subcommands(sub, f"{prefix} {name}"))
    return found


def cli_help() -> str:
    """Every ``--help`` of ``soccerzoo``, generated from the argparse parser at build time."""
    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "100"  # argparse wraps at the terminal's width: make it the same everywhere
    try:
        from soccerzoo.cli import build_parser

        parser = build_parser()
        parts = []
        for prog, sub in _subcommands(parser, "soccerzoo"):
            body = sub.format_help().rstrip()
            level = "##" if prog.count(" ") <= 1 else "###"
            parts.append(f"{level} `{prog}`\n\n```text\n$ {prog} --help\n{body}\n```\n")
        return "\n".join(parts)
    finally:
        if saved is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = saved


# -- committed benchmark output --------------------------------------------------------------------
def _rate(row: dict[str, Any]) -> str:
    rate, unit = float(row["rate"]), row["unit"]
    if unit == "fraction":
        return f"{rate:.3f}"
    if unit == "s" or abs(rate) < 100:
        return f"{rate:,.3f}"
    return f"{rate:,.0f}"


def _number(value: Any) -> str:
    return f"{value:,.1f}" if isinstance(value, float) else str(value)


def _machine_line(machine: dict[str, Any]) -> str:
    words = [f"{machine.get('cpu', 'unknown CPU')}, {machine.get('cores', '?')} cores"]
    if machine.get("platform"):
        words.append(machine["platform"])
    packages = ("python", "numpy", "numba", "torch", "pybullet", "torchrl", "rsl-rl-lib", "stable-baselines3")
    versions = ", ".join(f"{k} {machine[k]}" for k in packages if k in machine)
    if versions:
        words.append(versions)
    if machine.get("load_average"):
        load = " / ".join(f"{v:.2f}" for v in machine["load_average"])
        words.append(f"load average {load} (1 / 5 / 15 min, at the start)")
    return "; ".join(words)


def benchmark_results(folder: str, shift_headings: int = 0) -> str:
    directory = ROOT / folder
    order = ["vsss", "corner_kick", "full_match", "setplays"]  # the environments' order in the nav
    files = sorted(
        directory.glob("throughput_*.json"),
        key=lambda f: (next((i for i, e in enumerate(order) if e in f.stem), 9), f.name),
    )
    if not files:
        raise FileNotFoundError(f"benchmark_results: no JSON file in {folder}")
    parts = []
    for file in files:
        data = json.loads(file.read_text(encoding="utf-8"))
        rel = file.relative_to(ROOT).as_posix()
        head = "#" * (2 + shift_headings)
        lines = [f"{head} `{data.get('env', file.stem)}`", ""]
        facts = [
            ("file", f"`{rel}`"),
            ("command", f"`{data['command']}`" if data.get("command") else None),
            (
                "date",
                data.get("date") and data["date"] + (f" (took {data['took_s']:.0f} s)" if "took_s" in data else ""),
            ),
            ("commit", f"`{data['commit']}`" if data.get("commit") else None),
            ("machine", _machine_line(data.get("machine", {}))),
        ]
        lines += [f"* {k}: {v}" for k, v in facts if v]
        known = {"name", "batch", "rate", "unit"}
        details = any(set(row) - known for row in data["results"])  # e.g. the corner kick's counters
        lines += ["", "| what | batch | rate | unit |" + (" details |" if details else "")]
        lines.append("|---|---:|---:|---|" + ("---|" if details else ""))
        for row in data["results"]:
            name = str(row["name"])
            indent = len(name) - len(name.lstrip(" "))  # "  of which ...": parts of the row above
            name = "&emsp;" * (indent // 2) + name.strip().replace("|", "\\|")
            line = f"| {name} | {row['batch']:,} | {_rate(row)} | {row['unit']} |"
            if details:
                extra = ", ".join(f"{k.replace('_', ' ')} {_number(v)}" for k, v in row.items() if k not in known)
                line += f" {extra} |"
            lines.append(line)
        parts.append("\n".join(lines) + "\n")
    return "\n".join(parts)


def _facts(path: str, data: dict[str, Any]) -> list[str]:
    """The provenance lines of a committed report: file, command, date, commit, machine."""
    took = f" (took {data['took_s']:.0f} s)" if "took_s" in data else ""
    facts = [("file", f"`{path}`"), ("command", f"`{data['command']}`"), ("date", data["date"] + took),
             ("commit", f"`{data['commit']}`"), ("machine", _machine_line(data["machine"]))]  # fmt: skip
    return [f"* {k}: {v}" for k, v in facts]


def training_results(path: str) -> str:
    """The committed training benchmark: a row per baseline and scale, then its ratios."""
    data = json.loads((ROOT / path).read_text(encoding="utf-8"))
    lines = _facts(path, data)
    lines += ["", "| row | what | threads | worlds | updates/frame | frames/s | updates/s | ms/update | "
              "collection frames/s |", "|---|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for r in data["results"]:
        if "skipped" in r:
            lines.append(f"| {r['name']} | {r['what']} | {r['threads']} | | | skipped | | | |")
            continue
        ms, collect = r.get("ms_per_update"), r.get("collect_frames_per_s")
        lines.append(
            f"| {r['name']} | {r['what']} | {r['threads']} | {r['config']['num_envs']:,} "
            f"| {r['updates_per_frame']:.4f} | {r['frames_per_s']:,.1f} | {r['updates_per_s']:,.1f} "
            f"| {'-' if ms is None else f'{ms:,.1f}'} | {'-' if collect is None else f'{collect:,.0f}'} |"
        )
    ratios = []
    for key, value in data["comparison"].items():
        if isinstance(value, dict):
            same = "equal updates per frame" if value["equal_updates_per_frame"] else "updates per frame differ"
            ratios.append(f"* {key}: {value['frames_per_s']:.2f}x frames/s ({same})")
    if "target_met" in data["comparison"]:
        verdict = "met" if data["comparison"]["target_met"] else "not met"
        ratios.append(f"* target (SoccerZoo SAC on one thread >= {data['comparison']['target']:g}x SB3 SAC with one "
                      f"env, frames/s): {verdict}")  # fmt: skip
    for key, value in data["scaling"].items():
        labels = (("frames_per_s", "frames/s"), ("updates_per_s", "updates/s"),
                  ("collect_frames_per_s", "collection frames/s"))  # fmt: skip
        words = [f"{value[k]:.2f}x {label}" for k, label in labels if value.get(k) is not None]
        worlds = " v ".join(f"{w:,}" for w in value["worlds"])
        ratios.append(f"* {key} ({worlds} worlds): {', '.join(words)}")
    return "\n".join([*lines, "", *ratios]) + "\n"


def levels_table(path: str) -> str:
    """The committed ``full_match_levels`` report as the seed's Table 1 comparison, with its provenance."""
    file = ROOT / path
    data = json.loads(file.read_text(encoding="utf-8"))
    facts = [("file", f"`{path}`"), ("command", f"`{data['command']}`"), ("date", data["date"]),
             ("commit", f"`{data['commit']}`"), ("matches per pairing", f"{data['matches']}"),
             ("halves", f"2 x {data['half_time_s']:g} s"), ("seed", f"{data['seed']}")]  # fmt: skip
    lines = [f"* {k}: {v}" for k, v in facts]
    lines += ["", "| medium against | W | D | L | goals for | goals against | shots | passes | seed's Table 1 |",
              "|---|---:|---:|---:|---:|---:|---|---|---|"]  # fmt: skip
    for r in data["results"]:
        name, w, d, lo, gs, gc = data["seed_table_1"][r["opponent"]]
        lines.append(
            f"| {r['opponent']} | {r['wins']} | {r['draws']} | {r['losses']} | {r['goals_scored']:.2f} | "
            f"{r['goals_conceded']:.2f} | {r['shots'][0]:.1f} - {r['shots'][1]:.1f} | "
            f"{r['passes'][0]:.1f} - {r['passes'][1]:.1f} | {name}: W{w} D{d} L{lo}, {gs:.2f} - {gc:.2f} |"
        )
    return "\n".join(lines) + "\n"


def curriculum_table(path: str) -> str:
    """The committed ``curriculum_calibration`` report: returns per policy and difficulty, and the climbs."""
    file = ROOT / path
    data = json.loads(file.read_text(encoding="utf-8"))
    weights = ", ".join(f"{k} {v:g}" for k, v in data["reward_weights"].items())
    facts = [("file", f"`{path}`"), ("command", f"`{data['command'].strip()}`"), ("commit", f"`{data['commit']}`"),
             ("machine", data["machine"]), ("reward weights", weights),
             ("lambda, window", f"{data['lam']:g}, {data['window']} episodes")]  # fmt: skip
    lines = [f"* {k}: {v}" for k, v in facts]
    lines += ["", "| policy | difficulty | episodes | team scored | conceded | return (mean ± s.e.) | "
              "ball gradient | move | energy | goal |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for r in data["levels"]:
        t = r["terms"]
        lines.append(
            f"| {r['policy']} | {r['difficulty']:g} | {r['episodes']} | {r['scored']:.1%} | {r['conceded']:.1%} | "
            f"{r['return_mean']:.1f} ± {r['return_se']:.1f} | {t['ball_potential']:.1f} | {t['move']:.1f} | "
            f"{t['energy']:.1f} | {t['goal']:.1f} |"
        )
    lines += ["", "| policy | episodes (worlds) | final difficulty | first episode at each level |",
              "|---|---:|---:|---|"]  # fmt: skip
    for c in data["climbs"]:
        reached = ", ".join(f"{level}: {episode}" for level, episode in c["first_episode_at_level"].items())
        lines.append(f"| {c['policy']} | {c['episodes']} ({c['worlds']}) | {c['final_difficulty']:g} | {reached} |")
    return "\n".join(lines) + "\n"


# -- the hooks -----------------------------------------------------------------------------------
DIRECTIVES = {"docstring": docstring, "include": include, "cli_help": cli_help, "benchmark_results": benchmark_results,
              "levels_table": levels_table, "curriculum_table": curriculum_table,
              "training_results": training_results}  # fmt: skip


def _call(source: str, page: Any, files: Any) -> str:
    call = ast.parse(source.strip(), mode="eval").body
    if not isinstance(call, ast.Call) or not isinstance(call.func, ast.Name) or call.func.id not in DIRECTIVES:
        raise ValueError(f"{page.file.src_uri}: unknown directive {{{{ {source.strip()} }}}}")
    args = [ast.literal_eval(a) for a in call.args]
    kwargs = {k.arg: ast.literal_eval(k.value) for k in call.keywords}
    if call.func.id in ("include", "docstring"):
        kwargs.update(_page=page, _files=files)
    return DIRECTIVES[call.func.id](*args, **kwargs)


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any, **kwargs: Any) -> str:
    uri = page.file.src_uri
    if uri.startswith(LEADERBOARD_DIR + "/"):  # a committed table: links to what the site lacks become paths
        source = "leaderboards" + uri[len(LEADERBOARD_DIR) :]
        return _rewrite_links(markdown, source, uri, files, missing_images="text")
    return DIRECTIVE.sub(lambda m: _call(f"{m.group(1)}({m.group(2)})", page, files), markdown)


def on_files(files: Any, config: Any, **kwargs: Any) -> Any:
    """The leaderboard's committed tables and plots, under ``leaderboard/``."""
    from mkdocs.structure.files import File

    base = ROOT / "leaderboards"
    for path in sorted(base.rglob("*")):
        rel = path.relative_to(base)
        if not path.is_file() or {"results", "runs"} & set(rel.parts):  # result files, local runs
            continue
        if path.suffix == ".md" or (path.suffix == ".png" and "plots" in rel.parts):
            files.append(File.generated(config, f"{LEADERBOARD_DIR}/{rel.as_posix()}", abs_src_path=str(path)))
    return files
