"""Ball-position heat maps in rerun: the PNG of :func:`soccerzoo.envs.engine.heatmap.save_heatmaps`
as an image, and each map's numbers as a tensor, in a recording of their own."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .recorder import Recorder, RecordingConfig, import_rerun

__all__ = ["log_heatmaps"]


def log_heatmaps(
    png: str | os.PathLike[str],
    maps: Mapping[str, np.ndarray],
    output: RecordingConfig | str | os.PathLike[str],
    *,
    title: str = "ball position (attack to the right)",
) -> Path | None:
    """Log a heat-map PNG (``heatmap``) and the maps it shows (``heatmap/<title>``, tensors of
    the share of samples per cell, x along the pitch) to a recording; returns the ``.rrd`` path
    (``None`` when ``output`` is a viewer only)."""
    png = Path(png)
    if not png.is_file():
        raise FileNotFoundError(f"no heat-map image at {str(png)!r}")
    rr = import_rerun()
    import rerun.blueprint as rrb

    config = output if isinstance(output, RecordingConfig) else RecordingConfig(path=output)
    recorder = Recorder(config)
    blueprint = rrb.Blueprint(
        rrb.Horizontal(rrb.Spatial2DView(origin="heatmap", contents="heatmap", name=title),
                       rrb.TextDocumentView(origin="heatmap/info", name="maps"), column_shares=[4, 1]),
        auto_views=False,
    )  # fmt: skip
    with recorder:
        log = recorder.episode(f"heat map: {title}", blueprint)
        log.static("heatmap", rr.EncodedImage(contents=png.read_bytes(), media_type="image/png"))
        info = {}
        for name, m in maps.items():
            m = np.asarray(m, dtype=np.float32)
            log.static(f"heatmap/{_entity_name(name)}", rr.Tensor(m, dim_names=("x", "y")))
            info[name] = {"cells": list(m.shape), "max_share": float(m.max()) if m.size else 0.0}
        log.static("heatmap/info", rr.TextDocument(json.dumps(info, indent=2)))
    return recorder.path


def _entity_name(name: str) -> str:
    """A title as one entity-path part."""
    cleaned = "".join(c if c.isalnum() or c in "-_." else "_" for c in name.strip())
    return cleaned or "map"
