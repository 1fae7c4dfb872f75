"""Design sweeps, global sensitivity and optimisation of a pod.

A sweep varies any design or maneuver field by its path over a sample (full factorial, Latin
hypercube, Sobol, explicit lists, Monte Carlo seeds), measures every point, and writes the
results to an on-disk Zarr dataset as they arrive, so a killed sweep resumes where it stopped.
The points run in a local process pool or on Dask distributed, with the same results.

The pieces: :mod:`~podsim.sweep.spec` (the specification and its sample),
:mod:`~podsim.sweep.measures` and :mod:`~podsim.sweep.evaluate` (what a point measures),
:mod:`~podsim.sweep.store` (the Zarr results), :mod:`~podsim.sweep.executors` and
:mod:`~podsim.sweep.runner` (where and how the points run), :mod:`~podsim.sweep.jobs` (run,
resume, status), :mod:`~podsim.sweep.summary` and :mod:`~podsim.sweep.page` (the answer and
the report), :mod:`~podsim.sweep.sensitivity` (Sobol' indices, SALib),
:mod:`~podsim.sweep.optimize` and :mod:`~podsim.sweep.find` (the search, pymoo). The public
functions are ``podsim.load_spec``, ``podsim.sweep_spec``, ``podsim.run_sweep``,
``podsim.resume_sweep``, ``podsim.sweep_status`` and ``podsim.optimize``.
"""
