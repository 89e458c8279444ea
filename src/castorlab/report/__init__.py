"""The report (the main job, ``castorlab report``) and every picture castorlab draws.

- :mod:`~castorlab.report.data`: the context the figures are computed from, summary rows and
  figure data as typed objects.
- :mod:`~castorlab.report.figures`: one specification per figure (name, title, caption, compute,
  draw) and the summary rows without a figure; the report is a loop over them.
- :mod:`~castorlab.report.vehicle_api`: every call the report makes into :mod:`castorlab.vehicle`.
- :mod:`~castorlab.report.document`: compute every section, draw and write the files.
- :mod:`~castorlab.report.html`: the self-contained HTML page.
- :mod:`~castorlab.report.plots`: Matplotlib drawing primitives (castor in 3D, curves, design chart,
  trajectories, conditions), imported only when something is drawn.
"""
