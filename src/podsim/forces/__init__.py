"""Pure, vectorised force laws: air cushions and Inductrack magnets (SI in, SI out)."""
