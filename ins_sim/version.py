"""The package's version, in a module of its own so that run.json, the Monte Carlo's
fingerprint and ``ins-sim --version`` read it without importing anything else."""

__version__ = "0.1.0"
