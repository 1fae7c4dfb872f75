"""Design sweeps, global sensitivity and optimisation of a pod.

A sweep varies any design or maneuver field by its path over a sample (full factorial, Latin
hypercube, Sobol, explicit lists, Monte Carlo seeds), measures every point, and writes the
results to an on-disk Zarr dataset as they arrive, so a killed sweep resumes where it stopped.
The points run in a local process pool or on Dask distributed, with the same results.
"""
