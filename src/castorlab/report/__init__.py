"""The report (the main job) and every picture castorlab draws.

- :mod:`~castorlab.report.data`: what the report computes (summary rows, figure data).
- :mod:`~castorlab.report.plots`: Matplotlib drawings (castor in 3D, design chart, trajectories...).
"""
