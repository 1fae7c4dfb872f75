"""Thin air films of any pad shape: shape geometry (:mod:`.shapes`) and the 2-D compressible
Reynolds solver (:mod:`.reynolds`). Pure numerics, no OpenFOAM."""
