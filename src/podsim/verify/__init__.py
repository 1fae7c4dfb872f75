"""Independent verification of the vibration models (the paper's Table 2 check).

Two engines nobody here wrote rebuild the 3-DOF and 7-DOF views of a design from its geometry,
masses and linearised elements, without podsim's assembly (:mod:`podsim.models`):

- :mod:`podsim.verify.mujoco_model`: MJCF for MuJoCo (bodies, slide and hinge joints, every
  element a spring-damper between two sites), linearised by central differences through
  ``mj_forward`` and integrated by MuJoCo for a maneuver;
- :mod:`podsim.verify.symbolic`: equations of motion by Kane's method
  (``sympy.physics.mechanics``), linearised symbolically about the equilibrium;
- :mod:`podsim.verify.compare`: the per-mode table (frequencies, relative errors, MAC);
- :mod:`podsim.cli.verify`: ``podsim verify``.

:mod:`podsim.verify.pod` holds what both engines read: a ``PodDescription``, built by
``describe`` straight from the design and its static equilibrium
(:func:`podsim.equilibrium.solve`): body and module masses, positions and inertias from the
design, and each element's stiffness, damping and static force from the equilibrium's
per-element results. It does not use :mod:`podsim.models` or :mod:`podsim.assembly.massprops`'s
composition (only the design's own body inertia, :func:`podsim.assembly.massprops.body_inertia`,
which
is part of the design's definition).

Conventions (MODEL.md §1): design frame x forward, y left, z up, cushion faces at z = 0;
pitch is a rotation about +y (positive nose down), roll about +x (positive right side down).
Every element acts along a fixed unit ``direction`` between a point of ``body_a`` and a point
of ``body_b`` (or the guideway), with deformation ``delta = n . (d_a - d_b)`` and force on body
A ``preload - stiffness delta - damping delta'``.
"""
