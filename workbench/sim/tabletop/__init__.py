"""The tabletop scene kind: a UR5e with a parallel gripper, lidded boxes, a drawer, blocks and cups.

Its :data:`~workbench.sim.tabletop.kind.KIND` bundles the scene-file schema, the world, its
failure kinds, the goal reader for typed instructions and the 60-task suite.
"""
