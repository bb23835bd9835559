"""Shared pieces of the baselines: environment adapters, networks, the off-policy loop,
evaluation, logging, checkpoints and configuration."""
