"""A study of one chair: the request every front end builds, the domain's rules and the design answer.

The layer between the core (:mod:`castorlab.vehicle`) and the front ends (the report, the command
line, the app, and Python code that wants their answer): each front end builds its chair here and
renders the answer it gets, so that they give the same design.

- :mod:`~castorlab.study.request`: :class:`~castorlab.study.request.Chair` and
  :func:`~castorlab.study.request.build_chair`, the vehicle, handle and castors from any source,
  with one set of defaults and refusals.
- :mod:`~castorlab.study.rules`: which handle is pushed, which side the caregiver is on.
- :mod:`~castorlab.study.maneuvers`: the maneuvers every front end names the same way (2 % slopes).
- :mod:`~castorlab.study.answer`: :class:`~castorlab.study.answer.DesignAnswer`, the one design
  answer, its maneuver table and its design chart.
- :mod:`~castorlab.study.shimmy`: :class:`~castorlab.study.shimmy.ShimmyAnswer`, the designed
  chair's safety answer: its shimmy margin on a tire, the verdict there and every unstable mode.
- :mod:`~castorlab.study.words`: the answers in words.
"""
