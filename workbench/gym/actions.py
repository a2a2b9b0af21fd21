"""One subgoal as a Gymnasium action: three indices over the scene's vocabulary, or its text.

The index form is ``MultiDiscrete([n_actions, n_types, n_types + 1])``: the action, the target
type and the receptacle type, where receptacle index ``n_types`` means none. The text form is a
subgoal as a planner writes one (``"Put(Apple, Fridge)"``, ``"pick up the knife"``), read by the
planner's tolerant parser and grounded to the scene's types. A
:class:`~workbench.core.types.Subgoal` is accepted as it is.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from workbench.core.errors import PlanParseError
from workbench.core.types import Subgoal, Vocabulary
from workbench.planner.grounding import Grounder
from workbench.planner.parsing import parse_plan


class ActionError(ValueError):
    """An action that names no subgoal of the scene; ``str(e)`` says why, in one line."""


def action_space(vocab: Vocabulary) -> spaces.MultiDiscrete:
    """``[action, object, receptacle]`` indices; the last receptacle index is "none"."""
    n_types = len(vocab.object_types)
    return spaces.MultiDiscrete([len(vocab.actions), n_types, n_types + 1])


class ActionReader:
    """Turns an index triple, a text subgoal or a ``Subgoal`` into a ``Subgoal`` of one scene."""

    def __init__(self, vocab: Vocabulary) -> None:
        self.actions = list(vocab.actions)
        self.types = list(vocab.object_types)
        self._grounder = Grounder(self.types)

    def read(self, action: object) -> Subgoal:
        """The subgoal ``action`` names.

        Raises:
            ActionError: a text that holds no subgoal (or more than one), or indices out of range.
        """
        if isinstance(action, Subgoal):
            return action
        if isinstance(action, str):
            return self._text(action)
        return self._indices(action)

    def indices(self, subgoal: Subgoal) -> np.ndarray:
        """The index form of a subgoal over this scene's vocabulary (the inverse of ``read``)."""
        try:
            rec = (
                len(self.types)
                if subgoal.receptacle is None
                else self.types.index(subgoal.receptacle)
            )
            return np.array(
                [self.actions.index(subgoal.action), self.types.index(subgoal.object), rec],
                dtype=np.int64,
            )
        except ValueError:
            raise ActionError(f"{subgoal} is not over this scene's vocabulary") from None

    def _text(self, text: str) -> Subgoal:
        try:
            parsed = parse_plan(text, self.actions, self._grounder)
        except PlanParseError:
            raise ActionError(
                f"no subgoal could be read from {text!r} (write e.g. 'Pickup(Apple)' or "
                f"'Put(Apple, Fridge)'; actions: {', '.join(self.actions)})"
            ) from None
        if len(parsed.subgoals) > 1:
            raise ActionError(f"one subgoal per step, but {text!r} holds {len(parsed.subgoals)}")
        return parsed.subgoals[0]

    def _indices(self, action: object) -> Subgoal:
        try:
            values = [int(v) for v in np.asarray(action).reshape(-1)]
        except (TypeError, ValueError):
            raise ActionError(
                f"an action is a subgoal text or three indices, not {action!r}"
            ) from None
        if len(values) != 3:
            raise ActionError(f"an index action has 3 entries, not {len(values)}: {values}")
        act, obj, rec = values
        n = len(self.types)
        if not (0 <= act < len(self.actions) and 0 <= obj < n and 0 <= rec <= n):
            raise ActionError(
                f"index action {values} is out of range "
                f"(actions < {len(self.actions)}, objects < {n}, receptacle <= {n})"
            )
        return Subgoal(
            action=self.actions[act],
            object=self.types[obj],
            receptacle=None if rec == n else self.types[rec],
        )


__all__ = ["ActionError", "ActionReader", "action_space"]
