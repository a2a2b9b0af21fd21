"""The household scene kind: ALFRED's rooms with an agent body, articulated furniture and food.

Its :data:`~workbench.sim.household.kind.KIND` bundles the scene-file schema, the world, its
failure kinds, the goal reader for typed instructions and the kitchen's task suite.
"""
