"""From a design to its force elements: force laws built from the specs (:mod:`.build`), mass
properties (:mod:`.massprops`), elements placed about the CG (:mod:`.elements`), their static
states (:mod:`.statics`) and whether the design can work at all (:mod:`.feasibility`)."""
