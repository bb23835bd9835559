"""Checkpoints (soccerzoo.baselines.common.checkpoint): what they hold, and every way to get a bad one."""

from __future__ import annotations

import contextlib
import copy
import os
import pickle

import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("torchrl")

from soccerzoo.baselines.common.checkpoint import (  # noqa: E402
    EPISODE_LIMITS,
    FORMAT,
    REQUIRED_METADATA,
    VERSION,
    CheckpointError,
    checkpoint_digest,
    load_checkpoint,
    save_checkpoint,
)
from soccerzoo.baselines.common.config import load_config  # noqa: E402
from soccerzoo.baselines.common.policy import load_policy  # noqa: E402
from soccerzoo.baselines.train import train  # noqa: E402


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A finished tiny SAC run on VSSS: its config, folder and final checkpoint."""
    out = tmp_path_factory.mktemp("ckpt") / "run"
    config = load_config(
        env="vsss",
        algo="sac",
        overrides=[
            "train.steps=128",
            "train.num_envs=4",
            "train.frames_per_batch=64",
            "train.init_random_frames=64",
            "train.updates_per_batch=1",
            "train.eval_episodes=1",
            "train.eval_every=0",
            "train.checkpoint_every=0",
            "network.hidden=[16, 16]",
            "sac.buffer_size=500",
            "sac.batch_size=16",
            "train.seed=7",
        ],
        env_args=["max_cycles=30", "difficulty=0.3"],
    )
    train(config, out, progress=False)
    return config, out, out / "checkpoints" / "final.pt"


@pytest.fixture
def payload(trained):
    return torch.load(trained[2], weights_only=True)


def resave(tmp_path, payload, name="edited.pt"):
    """``payload`` saved with a digest that fits its edited contents (where it has any), so a
    test reaches the check it is about rather than the digest's."""
    if (
        isinstance(payload, dict)
        and isinstance(payload.get("metadata"), dict)
        and isinstance(payload.get("state"), dict)
    ):
        with contextlib.suppress(TypeError):  # a state that is not tables of tensors: no digest fits it
            payload["sha256"] = checkpoint_digest(payload["metadata"], payload["state"])
    path = tmp_path / name
    torch.save(payload, path)
    return path


# -- what a checkpoint holds ------------------------------------------------------------------
def test_metadata(trained, payload):
    config, _, path = trained
    assert payload["format"] == FORMAT and payload["version"] == VERSION
    meta = payload["metadata"]
    assert set(REQUIRED_METADATA) <= set(meta)
    assert meta["env"] == "vsss" and meta["env_id"] == "soccerzoo/vsss-v0"
    assert meta["env_args"] == {"max_cycles": 30, "difficulty": 0.3}
    assert meta["config"] == config.to_dict()
    assert meta["seed"] == 7 and meta["steps"] == 128
    for package in ("soccerzoo", "torch", "torchrl", "tensordict", "numpy", "python"):
        assert isinstance(meta["versions"][package], str) and meta["versions"][package]
    assert (
        meta["versions"]["torch"] == torch.__version__.split("+")[0] or meta["versions"]["torch"] in torch.__version__
    )
    assert isinstance(meta["commit"], str) and meta["commit"]
    assert meta["spaces"]["agents"] == ["blue_0"] and meta["spaces"]["obs_size"] == 21
    assert isinstance(meta["written"], str)
    assert set(payload["state"]) >= {"policy"}
    assert all(isinstance(v, torch.Tensor) for v in payload["state"]["policy"].values())


def test_load_checkpoint_and_policy(trained):
    _, _, path = trained
    loaded = load_checkpoint(path, env="vsss", algo="sac")
    assert loaded["metadata"]["env"] == "vsss"
    policy, meta = load_policy(str(path), env="vsss")
    assert meta["steps"] == 128
    import numpy as np

    action = policy({"blue_0": np.zeros(21, np.float32)}, {})["blue_0"]
    assert action.shape == (2,) and np.all(np.abs(action) <= 1)


def test_periodic_checkpoints_are_checkpoints_too(tmp_path):
    config = load_config(
        env="vsss",
        algo="td3",
        overrides=[
            "train.steps=192",
            "train.num_envs=2",
            "train.frames_per_batch=32",
            "train.init_random_frames=32",
            "train.updates_per_batch=1",
            "train.eval_episodes=1",
            "train.eval_every=0",
            "train.checkpoint_every=64",
            "network.hidden=[8]",
            "td3.buffer_size=500",
            "td3.batch_size=16",
        ],
        env_args=["max_cycles=30"],
    )
    train(config, tmp_path / "run", progress=False)
    names = sorted(p.name for p in (tmp_path / "run" / "checkpoints").iterdir())
    assert names == ["final.pt", "step_000000064.pt", "step_000000128.pt"]  # the last step: final.pt only
    assert load_checkpoint(tmp_path / "run" / "checkpoints" / "step_000000064.pt")["metadata"]["steps"] == 64


# -- files that are not checkpoints -----------------------------------------------------------
def test_missing_file(tmp_path):
    with pytest.raises(CheckpointError, match="does not exist"):
        load_checkpoint(tmp_path / "nope.pt")
    with pytest.raises(CheckpointError, match="does not exist"):
        load_policy(str(tmp_path / "nope.pt"))


@pytest.mark.parametrize("kind", ["truncated", "half", "random", "empty", "text"])
def test_unreadable_files(tmp_path, trained, kind):
    data = trained[2].read_bytes()
    content = {
        "truncated": data[: len(data) - 100],
        "half": data[: len(data) // 2],
        "random": os.urandom(4096),
        "empty": b"",
        "text": b"not a checkpoint\n",
    }[kind]
    path = tmp_path / "bad.pt"
    path.write_bytes(content)
    with pytest.raises(CheckpointError, match="not a readable checkpoint") as err:
        load_checkpoint(path)
    assert str(path) in str(err.value)
    with pytest.raises(CheckpointError):
        load_policy(str(path))


class _Evil:
    def __reduce__(self):
        return (print, ("code ran while loading",))


@pytest.mark.filterwarnings("ignore:Detected pickle protocol")
def test_a_pickle_with_code_is_refused(tmp_path, capsys):
    path = tmp_path / "evil.pt"
    torch.save({"format": FORMAT, "version": VERSION, "payload": _Evil()}, path)
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load_checkpoint(path)
    assert "code ran" not in capsys.readouterr().out
    plain = tmp_path / "plain.pkl"
    plain.write_bytes(pickle.dumps({"format": FORMAT}))
    with pytest.raises(CheckpointError):
        load_checkpoint(plain)


@pytest.mark.parametrize(
    "obj",
    [{"model": torch.zeros(3)}, torch.zeros(3), [1, 2, 3], {"format": "other-checkpoint", "version": 1}],
    ids=["state-dict", "tensor", "list", "foreign-format"],
)
def test_a_torch_file_that_is_not_ours(tmp_path, obj):
    path = resave(tmp_path, obj)
    with pytest.raises(CheckpointError, match="not a SoccerZoo checkpoint"):
        load_checkpoint(path)


@pytest.mark.parametrize("version", [0, 1, 3, "2", 2.0, None])
def test_wrong_version(tmp_path, payload, version):
    payload["version"] = version
    with pytest.raises(CheckpointError, match="version") as err:
        load_checkpoint(resave(tmp_path, payload))
    assert repr(version) in str(err.value)


@pytest.mark.parametrize("key", REQUIRED_METADATA)
def test_missing_metadata_key(tmp_path, payload, key):
    del payload["metadata"][key]
    with pytest.raises(CheckpointError, match="metadata lacks") as err:
        load_checkpoint(resave(tmp_path, payload))
    assert key in str(err.value)


def test_no_metadata_or_no_weights(tmp_path, payload):
    broken = copy.deepcopy(payload)
    del broken["metadata"]
    with pytest.raises(CheckpointError, match="no metadata"):
        load_checkpoint(resave(tmp_path, broken))
    broken = copy.deepcopy(payload)
    broken["state"] = {"critic": {}}
    with pytest.raises(CheckpointError, match="no policy weights"):
        load_checkpoint(resave(tmp_path, broken))


def test_save_refuses_incomplete_metadata(tmp_path):
    with pytest.raises(CheckpointError, match="lacks"):
        save_checkpoint(tmp_path / "x.pt", {"policy": {}}, {"env": "vsss"})
    assert not (tmp_path / "x.pt").exists()


# -- checkpoints that do not fit what is asked ------------------------------------------------
def test_env_and_algo_mismatch(trained):
    path = trained[2]
    with pytest.raises(CheckpointError, match="corner_kick"):
        load_checkpoint(path, env="corner_kick")
    with pytest.raises(CheckpointError, match="'vsss'"):
        load_policy(str(path), env="full_match")
    with pytest.raises(CheckpointError, match="td3"):
        load_checkpoint(path, algo="td3")


@pytest.mark.parametrize(
    "edit",
    [
        lambda m: m["config"]["network"].update(hidden=[32, 32]),  # wider than the weights
        lambda m: m["config"]["network"].update(hidden=[16]),  # fewer layers
        lambda m: m["spaces"].update(obs_size=40),  # another observation size
        lambda m: m["config"].update(algo="td3", algo_config={}),  # another algorithm's network
    ],
    ids=["wider", "shallower", "obs-size", "other-algo"],
)
def test_weights_that_do_not_fit_the_config(tmp_path, payload, edit):
    edit(payload["metadata"])
    path = resave(tmp_path, payload)
    load_checkpoint(path)  # the file itself is fine
    with pytest.raises(CheckpointError, match="do not fit"):
        load_policy(str(path))


@pytest.mark.parametrize(
    "edit",
    [
        lambda m: m["config"]["train"].update(steps="many"),
        lambda m: m["config"].update(algo="a2c"),
        lambda m: m["spaces"].pop("obs_size"),
        lambda m: m["spaces"].update(colour="red"),
    ],
    ids=["bad-config-value", "unknown-algo", "spaces-missing-key", "spaces-extra-key"],
)
def test_metadata_that_cannot_be_rebuilt(tmp_path, payload, edit):
    edit(payload["metadata"])
    with pytest.raises(CheckpointError, match="metadata does not describe"):
        load_policy(str(resave(tmp_path, payload)))


def test_saved_weights_are_on_the_cpu_and_detached(payload):
    for tensor in payload["state"]["policy"].values():
        assert tensor.device.type == "cpu" and not tensor.requires_grad


def test_metadata_config_that_is_not_a_table(tmp_path, payload):
    payload["metadata"]["config"] = "sac on vsss"
    path = resave(tmp_path, payload)
    with pytest.raises(CheckpointError):
        load_checkpoint(path, algo="sac")
    with pytest.raises(CheckpointError):
        load_policy(str(path))


def test_policy_weights_that_are_not_a_state_dict(tmp_path, payload):
    payload["state"]["policy"] = torch.zeros(3)
    with pytest.raises(CheckpointError):
        load_policy(str(resave(tmp_path, payload)))


# -- integrity: the digest --------------------------------------------------------------------
def test_a_checkpoint_carries_the_digest_of_its_contents(payload):
    assert payload["sha256"] == checkpoint_digest(payload["metadata"], payload["state"])
    edited = copy.deepcopy(payload)
    next(iter(edited["state"]["policy"].values())).view(-1)[0] += 1.0
    assert checkpoint_digest(edited["metadata"], edited["state"]) != payload["sha256"]


def flip_a_weight_bit(path) -> None:
    """Flip one bit in the bytes of the largest weight tensor, where it lies in the file."""
    weights = torch.load(path, weights_only=True)["state"]["policy"]
    largest = max(weights.values(), key=lambda t: t.numel())
    raw = largest.contiguous().view(torch.uint8).numpy().tobytes()
    data = bytearray(path.read_bytes())
    at = data.find(raw)
    assert at >= 0, "the tensor's bytes are stored as they are (uncompressed)"
    data[at + len(raw) // 2] ^= 0x10
    path.write_bytes(bytes(data))


def test_bit_flipped_checkpoint_is_refused(tmp_path, trained, capsys):
    from soccerzoo.cli import main

    path = tmp_path / "flipped.pt"
    path.write_bytes(trained[2].read_bytes())
    flip_a_weight_bit(path)
    loaded = torch.load(path, weights_only=True)  # torch itself reads the damaged file without complaint
    assert not all(torch.equal(loaded["state"]["policy"][k], v) for k, v in weights_of(trained[2]).items())
    with pytest.raises(CheckpointError, match="damaged") as err:
        load_checkpoint(path)
    assert str(path) in str(err.value)
    assert main(["evaluate", str(path), "--episodes", "1"]) == 2
    assert "damaged" in capsys.readouterr().err


def weights_of(path) -> dict:
    return torch.load(path, weights_only=True)["state"]["policy"]


def test_checkpoint_without_digest_is_refused(tmp_path, payload):
    del payload["sha256"]
    path = tmp_path / "nodigest.pt"
    torch.save(payload, path)
    with pytest.raises(CheckpointError, match="no integrity digest"):
        load_checkpoint(path)


def test_version_1_checkpoint_is_refused_with_the_reason(tmp_path, payload):
    payload["version"] = 1  # what SoccerZoo wrote before checkpoints carried a digest
    del payload["sha256"]
    path = tmp_path / "v1.pt"
    torch.save(payload, path)
    with pytest.raises(CheckpointError, match="version 1, written before checkpoints carried an integrity digest"):
        load_checkpoint(path)


def test_edited_metadata_without_a_new_digest_is_refused(tmp_path, payload):
    payload["metadata"]["env_args"]["max_cycles"] = 31  # one value changed, the digest kept
    path = tmp_path / "edited.pt"
    torch.save(payload, path)
    with pytest.raises(CheckpointError, match="damaged"):
        load_checkpoint(path)


# -- metadata: types, ranges and what a file may ask for ----------------------------------------
@pytest.mark.parametrize(
    "value", [-1, 0, "21", 21.0, True, 10**12], ids=["negative", "zero", "string", "float", "bool", "huge"]
)
def test_spaces_obs_size_out_of_range_is_refused(tmp_path, payload, value):
    payload["metadata"]["spaces"]["obs_size"] = value
    with pytest.raises(CheckpointError, match="metadata does not describe.*obs_size"):
        load_policy(str(resave(tmp_path, payload)))


@pytest.mark.parametrize(
    "edit",
    [
        lambda s: s.update(agents=[]),
        lambda s: s.update(agents=["blue_0", "blue_0"]),
        lambda s: s.update(agents="blue_0"),
        lambda s: s.update(discrete="no"),
        lambda s: s.update(action_size=-2),
        lambda s: s.update(agent_action_sizes=[3]),  # larger than action_size
        lambda s: s.update(agent_action_sizes=[2, 2]),  # one per agent
    ],
    ids=[
        "no-agents",
        "repeated-agent",
        "agents-not-a-list",
        "discrete-not-bool",
        "negative-action-size",
        "agent-size-too-big",
        "sizes-per-agent",
    ],  # fmt: skip
)
def test_spaces_of_the_wrong_shape_or_type_are_refused(tmp_path, payload, edit):
    edit(payload["metadata"]["spaces"])
    with pytest.raises(CheckpointError, match="metadata does not describe.*spaces"):
        load_policy(str(resave(tmp_path, payload)))


def test_hidden_layers_beyond_the_weights_are_refused_before_building(tmp_path, payload):
    payload["metadata"]["config"]["network"]["hidden"] = [10**6, 10**6]  # 10^12 weights if built
    with pytest.raises(CheckpointError, match=r"do not fit.*at least \d+ weights; the file holds 692"):
        load_policy(str(resave(tmp_path, payload)))


@pytest.mark.parametrize(
    "env, key, value",
    [("vsss", "max_cycles", 10**9), ("vsss", "max_cycles", float("inf")), ("vsss", "max_cycles", "30"),
     ("corner_kick", "max_time", 1e6), ("full_match", "half_time_s", 10**5)],
    ids=["vsss-huge", "vsss-inf", "vsss-string", "corner-kick-huge", "full-match-huge"],
)  # fmt: skip
def test_episode_length_beyond_the_limits_is_refused(tmp_path, payload, env, key, value):
    meta = payload["metadata"]
    meta["env"] = meta["config"]["env"] = env
    meta["env_args"] = {key: value}
    meta["config"]["env_args"] = {key: value}
    with pytest.raises(CheckpointError, match=key) as err:
        load_checkpoint(resave(tmp_path, payload))
    assert "tmp" in str(err.value) and (str(EPISODE_LIMITS[env][key]) in str(err.value) or "finite" in str(err.value))


def test_evaluate_refuses_a_checkpoint_asking_for_endless_episodes(tmp_path, payload, capsys):
    from soccerzoo.cli import main

    meta = payload["metadata"]
    meta["env_args"]["max_cycles"] = meta["config"]["env_args"]["max_cycles"] = 10**9
    path = resave(tmp_path, payload)
    assert main(["evaluate", str(path), "--episodes", "1"]) == 2  # at once, not after 10^9 steps
    err = capsys.readouterr().err
    assert "max_cycles" in err and str(path) in err


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda m: m.update(steps="many"), "'steps' must be a non-negative integer"),
        (lambda m: m.update(seed=-1), "'seed' must be a non-negative integer"),
        (lambda m: m.update(env="pong"), "'env' must be one of"),
        (lambda m: m.update(env_id=5), "'env_id' must be a string"),
        (lambda m: m.update(versions={"torch": 2}), "'versions' must map"),
        (lambda m: m["env_args"].update({"a b": 1}), "env_args keys must be argument names"),
        (lambda m: m["env_args"].update(deep=[[[[[1]]]]]), "env_args 'deep' must be"),
        (lambda m: m.update(env_args={"max_cycles": 40}), "differ from its config"),
    ],
    ids=["steps", "seed", "env", "env-id", "versions", "env-arg-key", "env-arg-depth", "env-args-config"],
)
def test_metadata_fields_of_the_wrong_type_or_range_are_refused(tmp_path, payload, edit, message):
    edit(payload["metadata"])
    path = resave(tmp_path, payload)
    with pytest.raises(CheckpointError, match=message) as err:
        load_checkpoint(path)
    assert str(path) in str(err.value)
