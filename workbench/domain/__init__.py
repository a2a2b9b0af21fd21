"""What the household domain is, as data: ALFRED's types, affordances and receptacle rules.

One table (``alfred.yaml``) read by every layer that needs these facts: the simulator's rules,
the planner's grounder and the offline reasoner. It sits just above :mod:`workbench.core` and
imports nothing else of the package.
"""

from workbench.domain.alfred import ALFRED, Domain, load_domain

__all__ = ["ALFRED", "Domain", "load_domain"]
