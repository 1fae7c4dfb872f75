"""CFD studies built on the cases: the lift map and its fit (:mod:`.liftmap`), the plenum grid
study (:mod:`.plenum_grid`), the ten-shape study (:mod:`.shapestudy`)."""
