"""Run configs: the shipped files, overrides, errors and round trips (soccerzoo.baselines.common.config)."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import pytest

pytest.importorskip("torchrl")

from soccerzoo.baselines.common import config as config_module  # noqa: E402
from soccerzoo.baselines.common.config import (  # noqa: E402
    ConfigError,
    CurriculumSettings,
    MultiAgentSettings,
    NetworkSettings,
    RunConfig,
    TrainSettings,
    default_config_path,
    load_config,
    parse_override,
    to_toml,
)
from soccerzoo.baselines.common.envs import check_applicable  # noqa: E402
from soccerzoo.baselines.registry import algorithm_config_class  # noqa: E402

CONFIG_DIR = Path(str(default_config_path("vsss", "sac"))).parent
SHIPPED = sorted(CONFIG_DIR.glob("*.toml"))
PAIRS = [
    ("vsss", "ddpg", ()),
    ("vsss", "td3", ()),
    ("vsss", "sac", ()),
    ("vsss", "ppo", ()),
    ("corner_kick", "ddpg", ()),
    ("corner_kick", "td3", ()),
    ("corner_kick", "sac", ()),
    ("full_match", "dqn", ()),
    ("full_match", "ddpg", ()),
    ("full_match", "td3", ()),
    ("full_match", "sac", ()),
    ("full_match", "ppo", ()),
    ("full_match", "dqn", ("control=setplay",)),
]
TABLES = {
    "train": TrainSettings,
    "network": NetworkSettings,
    "multiagent": MultiAgentSettings,
    "curriculum": CurriculumSettings,
}


def write(tmp_path: Path, text: str, name: str = "run.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# -- the shipped configs -----------------------------------------------------------------------
def test_thirteen_shipped_configs_one_per_pair():
    assert len(SHIPPED) == 13
    expected = {
        default_config_path(env, algo, {"control": "setplay"} if args else {}).name for env, algo, args in PAIRS
    }
    assert {p.name for p in SHIPPED} == expected


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_config_loads_and_fits_its_env(path):
    config = load_config(path)
    assert path.name.startswith(config.env + "_")
    assert path.stem.endswith("_" + config.algo)
    info = check_applicable(config.env, config.algo, config.env_args)  # the algorithm fits the action space
    assert config.algo in info.algorithms
    assert config.source == str(path)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_config_holds_every_hyperparameter(path):
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    algo = data["algo"]
    assert set(data) == {"env", "algo", "env_args", algo, *TABLES}
    for name, cls in [*TABLES.items(), (algo, algorithm_config_class(algo))]:
        fields = [f.name for f in dataclasses.fields(cls)]
        assert set(data[name]) == set(fields), f"{path.name} [{name}]: missing {set(fields) - set(data[name])}"


@pytest.mark.parametrize("env, algo, args", PAIRS, ids=lambda v: v if isinstance(v, str) else "-".join(v) or "-")
def test_load_by_env_and_algo_picks_the_shipped_file(env, algo, args):
    config = load_config(env=env, algo=algo, env_args=args)
    assert (config.env, config.algo) == (env, algo)
    name = f"{env}_setplay_{algo}.toml" if args else f"{env}_{algo}.toml"
    assert Path(config.source).name == name
    if args:
        assert config.env_args["control"] == "setplay"


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_vsss_sac_and_ddpg_carry_the_seeds_table_ii(algo):
    cfg = load_config(env="vsss", algo=algo).algo_config
    lrs = [cfg.lr] if algo == "sac" else [cfg.actor_lr, cfg.critic_lr]
    assert lrs == [2.5e-5] * len(lrs)
    assert (cfg.batch_size, cfg.buffer_size, cfg.gamma, cfg.target_update) == (256, 500_000, 0.99, 0.999)
    if algo == "ddpg":
        assert cfg.exploration_noise == 0.1


def test_vsss_sac_uses_the_curriculum():
    config = load_config(env="vsss", algo="sac")
    assert config.curriculum.enabled


@pytest.mark.parametrize("algo", ["td3", "sac", "ddpg"])
def test_corner_kick_uses_the_seeds_network(algo):
    config = load_config(env="corner_kick", algo=algo)
    assert config.network.hidden == [256, 128, 256]
    assert config.env_args.get("mode", "macro") == "macro"


# -- overrides ---------------------------------------------------------------------------------
def test_overrides_take_toml_values():
    config = load_config(
        env="vsss",
        algo="sac",
        overrides=[
            "train.steps=100",
            "network.hidden=[64, 64]",
            "sac.fixed_alpha=true",
            "sac.lr=1e-4",
            "network.activation=tanh",
            'multiagent.critic="centralised"',
            "env_args.max_cycles=50",
        ],
        env_args=["difficulty=0.5", "obs=rsoccer"],
    )
    assert config.train.steps == 100
    assert config.network.hidden == [64, 64]
    assert config.algo_config.fixed_alpha is True
    assert config.algo_config.lr == 1e-4
    assert config.network.activation == "tanh"  # a bare word is a string
    assert config.multiagent.critic == "centralised"
    assert config.env_args == {"difficulty": 0.5, "obs": "rsoccer", "max_cycles": 50}


def test_overrides_leave_the_rest_of_the_file_alone():
    base = load_config(env="vsss", algo="td3").to_dict()
    changed = load_config(env="vsss", algo="td3", overrides=["td3.actor_lr=1e-3"]).to_dict()
    assert changed["algo_config"].pop("actor_lr") == 1e-3
    base["algo_config"].pop("actor_lr")
    assert changed == base


@pytest.mark.parametrize(
    "text, value",
    [
        ("1e-4", 1e-4),
        ("true", True),
        ("false", False),
        ("[64, 64]", [64, 64]),
        ('"text"', "text"),
        ("medium", "medium"),
        ("5", 5),
        ("0.5", 0.5),
        ('["blue_0", "blue_1"]', ["blue_0", "blue_1"]),
    ],
)
def test_parse_override(text, value):
    parsed = parse_override(text)
    assert parsed == value and type(parsed) is type(value)


def test_env_args_select_the_setplay_config():
    config = load_config(env="full_match", algo="dqn", env_args=["control=setplay", "half_time_s=20.0"])
    assert Path(config.source).name == "full_match_setplay_dqn.toml"
    assert config.env_args["half_time_s"] == 20.0


# -- errors ------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "override, words",
    [
        ("train.stepz=1", ["stepz", "train"]),
        ("sac.learning_rate=1", ["learning_rate", "sac"]),
        ("foo.x=1", ["foo"]),
        ("td3.actor_lr=1e-3", ["td3"]),  # another algorithm's table
        ("train.steps=abc", ["steps"]),  # a string for an int
        ('train.steps="100"', ["steps"]),
        ("train.steps=true", ["steps"]),  # a bool for an int
        ("train.steps=1.5", ["steps"]),
        ("sac.fixed_alpha=1", ["fixed_alpha"]),
        ("sac.lr=nan", ["lr"]),
        ("curriculum.lam=nan", ["lam"]),
        ("curriculum.lam=inf", ["lam"]),
        ("network.hidden=[64, 0]", ["network.hidden"]),
        ("network.hidden=[]", ["network.hidden"]),
        ("network.hidden=64", ["hidden"]),
        ("network.activation=gelu", ["activation"]),
        ("multiagent.critic=central", ["critic"]),
        ("train.steps=0", ["train.steps"]),
        ("train.eval_every=-1", ["eval_every"]),
        ("train.device=tpu", ["device"]),
        ("train.frames_per_batch=100", ["frames_per_batch", "num_envs"]),  # not a multiple of 16
        ("train.steps", ["train.steps"]),  # no value
        ("steps=5", ["steps"]),  # no section
    ],
)
def test_bad_override_names_the_key(override, words):
    with pytest.raises(ConfigError) as err:
        load_config(env="vsss", algo="sac", overrides=[override])
    for word in words:
        assert word in str(err.value)


def test_frames_per_batch_must_be_a_multiple_of_num_envs():
    with pytest.raises(ConfigError, match="frames_per_batch"):
        load_config(env="vsss", algo="td3", overrides=["train.num_envs=3", "train.frames_per_batch=64"])
    ok = load_config(env="vsss", algo="td3", overrides=["train.num_envs=4", "train.frames_per_batch=64"])
    assert ok.train.frames_per_batch == 64


def test_bad_env_arg_string():
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        load_config(env="vsss", algo="sac", env_args=["difficulty"])
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        load_config(env="vsss", algo="sac", env_args=["=1"])


def test_unknown_key_and_section_in_a_file(tmp_path):
    text = to_toml(load_config(env="vsss", algo="sac"))
    with pytest.raises(ConfigError, match="bogus") as err:
        load_config(write(tmp_path, text.replace("[train]\n", "[train]\nbogus = 1\n")))
    assert "run.toml" in str(err.value)  # names the file
    with pytest.raises(ConfigError, match="extra"):
        load_config(write(tmp_path, text + "\n[extra]\nx = 1\n"))
    with pytest.raises(ConfigError, match="td3"):
        load_config(write(tmp_path, text + "\n[td3]\nactor_lr = 1.0\n"))
    with pytest.raises(ConfigError, match="steps"):
        load_config(write(tmp_path, text.replace("steps = 2000000", 'steps = "many"')))


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "nope.toml")
    with pytest.raises(ConfigError, match="not a valid TOML"):
        load_config(write(tmp_path, 'env = "vsss"\nalgo = \n[train\n'))
    with pytest.raises(ConfigError, match="not a valid TOML"):
        bad = tmp_path / "binary.toml"
        bad.write_bytes(b"\xff\xfe\x00garbage")
        load_config(bad)
    with pytest.raises(ConfigError, match="env"):
        load_config(write(tmp_path, 'algo = "sac"\n'))
    with pytest.raises(ConfigError, match="algo"):
        load_config(write(tmp_path, 'env = "vsss"\nalgo = "a2c"\n'))


def test_env_and_algo_must_match_the_file():
    path = default_config_path("vsss", "sac")
    assert load_config(path, env="vsss", algo="sac").algo == "sac"
    with pytest.raises(ConfigError, match="td3"):
        load_config(path, algo="td3")
    with pytest.raises(ConfigError, match="corner_kick"):
        load_config(path, env="corner_kick")


def test_no_shipped_config_and_no_file():
    with pytest.raises(ConfigError, match="dqn"):
        load_config(env="vsss", algo="dqn")
    with pytest.raises(ConfigError, match="env and algo"):
        load_config(env="vsss")
    with pytest.raises(ConfigError, match="pong"):
        load_config(env="pong", algo="sac")
    with pytest.raises(ConfigError, match="a2c"):
        load_config(env="vsss", algo="a2c")


def test_a_table_that_is_not_a_table(tmp_path):
    text = to_toml(load_config(env="vsss", algo="sac"))
    network = text[text.index("[network]") : text.index("[multiagent]")]
    with pytest.raises(ConfigError, match="network"):
        load_config(write(tmp_path, text.replace(network, "").replace('algo = "sac"', 'algo = "sac"\nnetwork = 3')))


def test_env_args_that_is_not_a_table(tmp_path):
    text = to_toml(load_config(env="vsss", algo="sac")).replace("[env_args]\ndifficulty = 0.0\n", "")
    path = write(tmp_path, text.replace('algo = "sac"', 'algo = "sac"\nenv_args = 3'))
    with pytest.raises(ConfigError, match="env_args"):
        load_config(path)


def test_left_out_keys_and_tables_take_the_defaults(tmp_path):
    """As the config module documents: only the shipped files must be complete."""
    text = to_toml(load_config(env="vsss", algo="sac"))
    config = load_config(write(tmp_path, text[: text.index("[curriculum]")].replace("threads = 1\n", "")))
    assert config.curriculum == CurriculumSettings()
    assert config.train.threads == TrainSettings().threads


# -- round trips ------------------------------------------------------------------------------
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_to_toml_round_trips(tmp_path, path):
    config = load_config(path)
    again = load_config(write(tmp_path, to_toml(config)))
    assert again.to_dict() == config.to_dict()
    assert RunConfig.from_dict(config.to_dict()).to_dict() == config.to_dict()


def test_round_trip_with_unusual_values(tmp_path):
    config = load_config(
        env="vsss",
        algo="sac",
        overrides=["sac.target_entropy=-1.5", "sac.lr=1e-7", "network.hidden=[3]", "train.steps=123456789"],
        env_args=['controlled=["blue_0", "yellow_2"]', 'label="say \\"hi\\" \\\\ back"', "difficulty=0.25"],
    )
    assert config.env_args["label"] == 'say "hi" \\ back'
    again = load_config(write(tmp_path, to_toml(config)))
    assert again.to_dict() == config.to_dict()
    assert RunConfig.from_dict(again.to_dict(), source="x").to_dict() == config.to_dict()
    # the printed file is a complete config: every table and key
    data = tomllib.loads(to_toml(config))
    for name, cls in [*TABLES.items(), ("sac", algorithm_config_class("sac"))]:
        assert set(data[name]) == {f.name for f in dataclasses.fields(cls)}


@pytest.mark.parametrize(
    "value", ["two\nlines", "tab\there", "nul\x00", "esc\x1b", "cr\r", "uni\u00e9\U0001f600", 'q"q\\'], ids=repr
)
def test_to_toml_escapes_strings_and_keys(tmp_path, value):
    config = load_config(env="vsss", algo="sac", overrides=['env_args.opts={"a.b" = 1, "c d" = 2}'])
    config.env_args["note"] = value
    config.env_args["odd key"] = value
    again = load_config(write(tmp_path, to_toml(config)))
    assert again.to_dict() == config.to_dict()


def test_to_toml_escapes_delete(tmp_path):
    config = load_config(env="vsss", algo="sac")
    config.env_args["note"] = "a\x7fb"
    again = load_config(write(tmp_path, to_toml(config)))
    assert again.env_args["note"] == "a\x7fb"


def test_from_dict_checks_like_a_file():
    data = load_config(env="vsss", algo="sac").to_dict()
    data["train"]["steps"] = "many"
    with pytest.raises(ConfigError, match="steps"):
        RunConfig.from_dict(data)
    data = load_config(env="vsss", algo="sac").to_dict()
    data["algo_config"]["nope"] = 1
    with pytest.raises(ConfigError, match="nope"):
        RunConfig.from_dict(data)


# -- check_applicable -------------------------------------------------------------------------
def test_check_applicable_refuses_dqn_on_vsss():
    with pytest.raises(ConfigError) as err:
        check_applicable("vsss", "dqn", {})
    for algo in ("ddpg", "td3", "sac", "ppo"):
        assert algo in str(err.value)


def test_check_applicable_refuses_sac_on_discrete_full_match():
    with pytest.raises(ConfigError) as err:
        check_applicable("full_match", "sac", {"action_type": "discrete"})
    assert "dqn" in str(err.value) and "action_type=continuous" in str(err.value)
    assert check_applicable("full_match", "sac", {"action_type": "continuous"}).algorithms == (
        "ddpg",
        "td3",
        "sac",
        "ppo",
    )
    with pytest.raises(ConfigError, match="dqn"):
        check_applicable("full_match", "ppo", {"control": "setplay"})
    with pytest.raises(ConfigError, match="ddpg, td3, sac"):
        check_applicable("corner_kick", "ppo", {})
    with pytest.raises(ConfigError, match="pong"):
        check_applicable("pong", "sac", {})


def test_module_lists_its_sections():
    assert set(config_module.SECTIONS) == set(TABLES)
