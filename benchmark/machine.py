"""What machine a measurement ran on: :func:`soccerzoo.baselines.common.machine.cpu_model`, named here for
the benchmarks that import it from :mod:`soccerzoo.benchmark` (``throughput``)."""

from soccerzoo.baselines.common.machine import cpu_model

__all__ = ["cpu_model"]
