"""OpenFOAM cases of cushions: wedge blocks (:mod:`.blocks`), axisymmetric thin film
(:mod:`.axisym`), the paper's plenum cushion (:mod:`.plenum_case`), 3-D square pads
(:mod:`.box3d`)."""
