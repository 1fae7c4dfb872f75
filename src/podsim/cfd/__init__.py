"""OpenFOAM cushion CFD (MODEL.md §3c), a leaf of podsim: nothing else imports it.

- :mod:`podsim.cfd.openfoam`: dictionaries, running, log parsing, the parallel cached runner;
- :mod:`podsim.cfd.cases`: the case writers (wedge blocks, thin film, plenum, 3-D square);
- :mod:`podsim.cfd.studies`: the lift map and its fit, the grid study, the shape study.

The maps it ships are written to ``podsim/forces/data`` and read by :mod:`podsim.forces.tables`
without any CFD code; the film solver and the pad shapes are in :mod:`podsim.film`.
"""
