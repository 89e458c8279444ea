"""A whole vehicle on its castors: steady motion, cant design, simulation, stability, tipping.

- :mod:`~castorlab.vehicle.model`: :class:`Vehicle` (rear axle, castor mounts, handles, wheel stiffnesses),
  presets and files.
- :mod:`~castorlab.vehicle._balance`: the one whole-vehicle balance, six equations of the rigid body, that
  the steady state and the simulation share.
- :mod:`~castorlab.vehicle.steady`: steady straight motion, turns and slopes; maneuvers and use profiles.
- :mod:`~castorlab.vehicle.cant_design`: the cant (and rake) that zeroes the caregiver's free moment.
- :mod:`~castorlab.vehicle.simulate`: time-domain pushing by a caregiver, with its energy balance.
- :mod:`~castorlab.vehicle.stability`: eigenvalues of straight running.
- :mod:`~castorlab.vehicle.tipping`: the slopes and push forces at which a wheel lifts off.
"""
