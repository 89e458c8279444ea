"""One castor: its design, the geometry of its frames, kinematics, loads, the
cosine approximation and the no-slip swivel (spec sections 2-5).

Modules, in the order data flows through them:

- :mod:`~castorlab.castor.design`: :class:`Castor`, the seven design variables, presets and files.
- :mod:`~castorlab.castor.geometry`: the spec's frames as numbers (the one kernel).
- :mod:`~castorlab.castor.kinematics`: unit vectors, points, camber, heading, height of D.
- :mod:`~castorlab.castor.loads`: the quasi-static equilibrium and the loads on vehicle and bearings,
  computed by the kernels of :mod:`~castorlab.castor.loads_polynomial` (one design) and
  :mod:`~castorlab.castor.loads_kernel` (any request).
- :mod:`~castorlab.castor.cosine`: the cosine approximation and how far it is off.
- :mod:`~castorlab.castor.swivel`: the steady swivel angle and the no-slip swivel rate.
- :mod:`~castorlab.castor.wedge`: the wedge adapter that sets cant and rake, and how to turn it
  (its solid model is at the edge, in :mod:`castorlab.cad`).
"""
