"""OpenFOAM cushion CFD (MODEL.md §3c): case writers, parallel cached runner, lift map.

Modules (import them directly; nothing heavy happens at import):

- :mod:`podsim.cfd.foam` -- generic OpenFOAM dictionary/field writing, running, log parsing.
- :mod:`podsim.cfd.runner` -- :class:`~podsim.cfd.runner.CaseSpec`, convergence judgement,
  parallel cached execution.
- :mod:`podsim.cfd.foam_run` -- running utilities, log and result parsing (re-exported by foam).
- :mod:`podsim.cfd.blocks` -- structured multi-block blockMeshDict of a wedge.
- :mod:`podsim.cfd.axisym` -- shared wedge set-up and the thin-film case.
- :mod:`podsim.cfd.plenum_case` -- the paper's plenum cushion case.
- :mod:`podsim.cfd.liftmap` -- the supply-pressure x gap map, its fit and the ROM comparison.
- :mod:`podsim.cfd.cli` -- ``podsim cfd case`` / ``podsim cfd map``.

The shipped map (``data/circle_map.json``) is read by :func:`podsim.cfd.liftmap.shipped_map`.
"""
