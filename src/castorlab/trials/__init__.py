"""Treadmill-rig, wheelchair and kick-test trials: reading, analysis and synthetic data.

- :mod:`~castorlab.trials.io`: the dataset format (TOML manifest, CSV/Parquet trials).
- :mod:`~castorlab.trials.analysis`: steady windows, rolling resistance, model error, pull forces.
- :mod:`~castorlab.trials.kick_test`: kick-test datasets: the tire and swivel damping of a castor,
  and what they mean for shimmy.
- :mod:`~castorlab.trials.synthetic`: simulated rig and wheelchair trials with sensor noise.
- :mod:`~castorlab.trials.examples`: the shipped example datasets, made by the simulators.
"""
