"""Render the documentation's pictures with the environments themselves, into ``docs/images/``.

    python docs/make_pictures.py            # needs the corner-kick extra (pybullet) and Pillow

Every picture is a ``render_mode="rgb_array"`` frame (or a short run of them, as a GIF) of an
episode with a fixed seed and fixed policies (the scripted references, or random actions from
a seeded generator), so running the script again gives the same frames. They are scaled down
and, for the GIFs, reduced to a small palette, to keep the committed images small (about
200 KB together). Run it after a change to an environment's rendering and commit the images.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

import numpy as np

IMAGES = Path(__file__).resolve().parent / "images"


def _image(frame: np.ndarray, width: int):
    from PIL import Image

    image = Image.fromarray(np.ascontiguousarray(frame))
    height = round(image.height * width / image.width)
    return image.resize((width, height), Image.Resampling.LANCZOS)


def save_png(path: Path, frame: np.ndarray, width: int) -> None:
    from PIL import Image

    _image(frame, width).quantize(colors=64, method=Image.Quantize.FASTOCTREE, dither=0).save(path, optimize=True)


def save_gif(path: Path, frames: list[np.ndarray], width: int, frame_ms: int) -> None:
    from PIL import Image

    images = [_image(f, width) for f in frames]
    # one palette for the whole animation, from a frame strip, so colours do not flicker
    strip = Image.new("RGB", (images[0].width, images[0].height * min(len(images), 4)))
    for i, image in enumerate(images[:: max(len(images) // 4, 1)][:4]):
        strip.paste(image, (0, i * images[0].height))
    palette = strip.quantize(colors=64, method=Image.Quantize.FASTOCTREE, dither=0)  # keeps small saturated areas
    quantized = [image.quantize(palette=palette, dither=0) for image in images]
    quantized[0].save(path, save_all=True, append_images=quantized[1:], duration=frame_ms, loop=0, optimize=True,
                      disposal=1)  # fmt: skip


def vsss_frames(steps: int = 120, every: int = 3) -> list[np.ndarray]:
    """The scripted attacker (blue 0) against the built-in team at difficulty 0.5, seed 3."""
    from soccerzoo.envs import vsss_v0
    from soccerzoo.envs.vsss import scripted_attacker

    env = vsss_v0.parallel_env(render_mode="rgb_array", difficulty=0.5)
    obs, _ = env.reset(seed=3)
    frames = [env.render()]
    for t in range(steps):
        if not env.agents:
            break
        obs, *_ = env.step({"blue_0": scripted_attacker(obs["blue_0"])})
        if (t + 1) % every == 0:
            frames.append(env.render())
    env.close()
    return frames


def corner_kick_frames(every: int = 8) -> list[np.ndarray]:
    """The scripted set play, cycle by cycle (continuous mode), no opponents, seed 0: a goal after 8 s."""
    from soccerzoo.envs import corner_kick_v0

    env = corner_kick_v0.parallel_env(render_mode="rgb_array", mode="continuous", side=1)
    obs, _ = env.reset(seed=0)
    frames = [env.render()]
    t = 0
    while env.agents:
        obs, *_ = env.step(corner_kick_v0.scripted_continuous_actions(obs, env.config))
        t += 1
        if t % every == 0 or not env.agents:
            frames.append(env.render())
    frames += [frames[-1]] * 6  # hold the last picture a moment before the loop starts again
    env.close()
    return frames


def full_match_frame(steps: int = 600) -> np.ndarray:
    """Two built-in medium teams' 11 v 11 after 12 s of play (random skills for the left team), seed 0."""
    from soccerzoo.envs import full_match_v0

    env = full_match_v0.parallel_env(render_mode="rgb_array")
    _, infos = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(steps):
        actions = {a: int(rng.choice(np.flatnonzero(infos[a]["action_mask"]))) for a in env.agents}
        _, _, _, _, infos = env.step(actions)
    frame = env.render()
    env.close()
    return frame


def setplay_frame(decisions: int = 6) -> np.ndarray:
    """Set-play selection against the weak team: the match after a few random valid clusters, seed 0."""
    from soccerzoo.envs import full_match_v0

    env = full_match_v0.parallel_env(render_mode="rgb_array", control="setplay", opponent="weak")
    _, infos = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(decisions):
        if not env.agents:
            break
        mask = infos["left_selector"]["action_mask"]
        action = int(rng.choice(np.flatnonzero(mask))) if mask.any() else 0
        _, _, _, _, infos = env.step({"left_selector": action})
    frame = env.render()
    env.close()
    return frame


def gymnasium_frame(steps: int = 45) -> np.ndarray:
    """``gymnasium.make("soccerzoo/VSSSAttacker-v0")``'s own picture, random actions, seed 7."""
    import gymnasium

    import soccerzoo.envs  # noqa: F401 (registers the ids)

    env = gymnasium.make("soccerzoo/VSSSAttacker-v0", render_mode="rgb_array", difficulty=0.25)
    env.reset(seed=7)
    env.action_space.seed(7)
    for _ in range(steps):
        env.step(env.action_space.sample())
    frame = env.render()
    env.close()
    return frame


PICTURES: dict[str, Callable[[Path], None]] = {
    "vsss_v0.gif": lambda p: save_gif(p, vsss_frames(), width=360, frame_ms=75),
    "corner_kick_v0.gif": lambda p: save_gif(p, corner_kick_frames(), width=300, frame_ms=160),
    "full_match_v0.png": lambda p: save_png(p, full_match_frame(), width=560),
    "full_match_v0_setplay.png": lambda p: save_png(p, setplay_frame(), width=560),
    "gymnasium_vsss_attacker.png": lambda p: save_png(p, gymnasium_frame(), width=400),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help=f"pictures to render, of {', '.join(PICTURES)} (default: all)")
    parser.add_argument("--out", type=Path, default=IMAGES, help="folder (default: docs/images)")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.names) - set(PICTURES))
    if unknown:
        parser.error(f"unknown pictures {unknown}: choose from {', '.join(PICTURES)}")
    args.out.mkdir(parents=True, exist_ok=True)
    for name in args.names or PICTURES:
        path = args.out / name
        PICTURES[name](path)
        print(f"{path}: {path.stat().st_size / 1024:.0f} KB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
