"""The report layer: figures, the self-contained HTML report and the Markdown report.

Everything here reads result objects (a study's :class:`~podsim.study.StudySummary`, the
:class:`~podsim.equilibrium.Equilibrium`, modal results, run summaries, time-response
Datasets) and turns them into files for people; nothing here computes physics.

- :mod:`podsim.report.figures`: matplotlib figures (imported lazily, Agg backend, no pyplot
  state) and :func:`~podsim.report.figures.png` to turn one into PNG bytes.
- :mod:`podsim.report.html`: :func:`~podsim.report.html.render_html`, one HTML file with
  inline CSS and the figures embedded as data URIs (opens offline, needs no JavaScript).
- :mod:`podsim.report.markdown`: :func:`~podsim.report.markdown.render_markdown`.
- :mod:`podsim.report.tables`: the rows both reports share (units at the edge, read from each
  result's declared units).

The headless-browser probe the tests use to open a report lives with the tests
(``tests/integration/browser.py``).
"""
