"""Reading instructions: the words of each domain and what an instruction asks for.

Everyday English and domain words (synonyms, cue words, prepositions), mentions of objects, and
the rule-based readings of an instruction: :func:`~workbench.language.interpret.interpret`
(household: ALFRED task type and parameters) and
:func:`~workbench.language.tabletop_language.read_instruction` (tabletop: the operations it asks
for). The offline reasoner plans from these readings, and each scene kind reads a typed
instruction's goal with them. Imports only :mod:`workbench.core` and :mod:`workbench.domain`.
"""
