"""One castor: its design, its frames, kinematics and loads, the no-slip swivel, its mass, its tire
and its shimmy (spec sections 2-5, 8 and 10). The vehicle (:mod:`castorlab.vehicle`) is built on it.

Modules, in the order data flows through them:

- :mod:`~castorlab.castor.design`: :class:`Castor`, the seven design variables, presets and files.
- :mod:`~castorlab.castor.frames`: the spec's frames and points, written once for floats and arrays.
- :mod:`~castorlab.castor.kinematics`: unit vectors, points, camber, heading, height of D.
- :mod:`~castorlab.castor.wrench`: the ground's wrench on the wheel, written once for floats and arrays.
- :mod:`~castorlab.castor.loads`: the quasi-static equilibrium of a massless castor and the loads on
  vehicle and bearings.
- :mod:`~castorlab.castor.cosine`: the cosine approximation and how far it is off.
- :mod:`~castorlab.castor.swivel`: the steady swivel angle and the no-slip swivel rate.
- :mod:`~castorlab.castor.mass`: :class:`~castorlab.castor.mass.CastorMass`, the fork's and the
  wheel's mass properties.
- :mod:`~castorlab.castor.body`: the castor as a body with mass on its swivel joint (the kernel).
- :mod:`~castorlab.castor.weight`: what the castor's weight does in statics (its center of mass, its
  swivel moment and lateral force, the neutral swivel).
- :mod:`~castorlab.castor.balance`: the castor's balance about its swivel axis at any state of its mount.
- :mod:`~castorlab.castor.tire`: :class:`~castorlab.castor.tire.Tire`, the compliant tire's law,
  presets and estimates.
- :mod:`~castorlab.castor.tire_steady`: a castor rolling steadily straight on that tire.
- :mod:`~castorlab.castor.tire_fit`: the tire and the swivel damping measured by a kick test.
- :mod:`~castorlab.castor.shimmy`: the towed castor's swivel dynamics on the tire, linearized and simulated.
- :mod:`~castorlab.castor.shimmy_design`: designing against shimmy: closed forms, the trail-speed
  chart, the swivel damping it needs.
- :mod:`~castorlab.castor.shimmy_margin`: how far a towed castor is from shimmy (the largest
  relaxation length, the least swivel damping).
- :mod:`~castorlab.castor.wedge`: the wedge adapter that sets cant and rake, and how to turn it
  (its solid model is at the edge, in :mod:`castorlab.cad`).
"""
