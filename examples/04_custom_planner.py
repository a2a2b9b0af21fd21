"""Bring your own planner: a step-wise planner in one file, run like any built-in one.

``StepwisePlanner`` plans one subgoal at a time. Before every step it asks the model for the
subgoals that remain, given the instruction, the scene's vocabulary, the steps done so far, how
the last one went and the objects seen; it executes only the first of them and asks again. There
is no self-QA and no vision call: a failed step is simply reported in the next question, and a
step the model keeps proposing after it has failed ``max_retries + 1`` times ends the episode.
The offline reasoner answers this prompt as it answers the Task Planner's without self-QA (from
the instruction and the vocabulary alone), so offline a failed step is retried, not repaired;
a real model reads the failure and the objects seen in the question. It brings its own prompt
template (``NEXT_STEPS``, below), so its calls are recorded with that template's name and hash,
and ``workbench replay SESSION --planner examples/04_custom_planner.py:StepwisePlanner``
answers them like any other (a replay loads planner code only when it is named on its command
line, never because a session names it).

Use it from the command line (any scene, any backend, every evaluation)::

    workbench run --planner examples/04_custom_planner.py:StepwisePlanner \\
        --instruction "Put a washed apple in the fridge"
    workbench eval suite --limit 3 --planner examples/04_custom_planner.py:StepwisePlanner

or run this file, which plans one instruction in the kitchen and prints each question's answer
and the outcome (the session goes to a temporary folder unless ``--out DIR`` is given). Runs
offline in a few seconds.
"""

from __future__ import annotations

import argparse
import re
import tempfile
from pathlib import Path

from workbench.core.errors import PlanParseError
from workbench.planner.api import (
    Grounder,
    LoopState,
    Notice,
    Plan,
    PlanEvent,
    PlannerContext,
    Subgoal,
    describe_changes,
    parse_plan,
    parse_template,
    vocabulary_variables,
)

NEXT_STEPS = parse_template(
    """---
name: stepwise_next
purpose: tp
description: Step-wise planner — the subgoals that remain, from what has been done and seen.
placeholders: [instruction, actions, objects, rules, done, last, observed]
---
You are the task planner of a robot. The robot can do these actions: {actions}.
It gets to objects by itself, so never plan walking or moving. Objects in this scene: {objects}.

Rules of this world:
{rules}

Instruction: {instruction}

Steps done so far:
{done}

The last step: {last}
Objects the robot has seen so far: {observed}

Write the subgoals that remain, one per line, numbered from 1, as Action(Object) or
Action(Object, Receptacle), using only the actions and object names above. The first one is
what the robot does next. If nothing remains, write "No steps remain." Nothing else.
""",
    origin="examples/04_custom_planner.py:NEXT_STEPS",
)
"""The planner's one prompt, as data: strict placeholders, and a hash recorded with each call."""

_NOTHING_LEFT = re.compile(r"\bno (more )?(steps?|subgoals?) remain", re.I)


class StepwisePlanner:
    """Asks for the remaining subgoals before every step and executes only the first."""

    description = (
        "Step-wise: before each step, asks for the subgoals that remain and executes the first."
    )
    needs_examples = False

    def __init__(self, context: PlannerContext) -> None:
        self.context = context
        self.env = context.env
        self.limits = context.limits
        self.vocab = context.env.vocabulary()
        self.grounder = Grounder(self.vocab.object_types)
        self.state = LoopState()
        self.ask = context.calls(self.state)
        self.todo: list[Subgoal] = []
        """The remaining subgoals of the latest answer; ``todo[0]`` is executed next."""
        self.tries: dict[str, int] = {}
        """Failed executions per subgoal, so a step that keeps failing ends the episode."""

    # -- the Planner protocol ------------------------------------------------------------------
    def plan(self, instruction: str) -> Plan:
        self.state.instruction = instruction
        todo = self._remaining("(nothing yet)")
        if todo is None:
            raise PlanParseError("the model's first answer holds no subgoals")
        self.todo = todo
        self.state.plan = Plan(version=1, subgoals=list(todo), reason="initial plan")
        self.context.emit(
            PlanEvent(plan=self.state.plan, changes=[f"+ {sg}" for sg in self.state.plan.subgoals])
        )
        return self.state.plan

    def step(self) -> bool:
        st = self.state
        if st.finished:
            return False
        if st.plan is None:
            raise RuntimeError("step() before plan()")
        if not self.todo:
            return self._finish(True, "plan completed")
        if st.steps >= self.limits.max_steps:
            return self._finish(False, f"step limit reached ({self.limits.max_steps})")
        sg = self.todo[0]
        view = self.env.execute(sg, st.index, st.attempt, st.plan.version)
        st.steps += 1
        st.observed |= view.observation.visible_types
        if view.success:
            st.completed_steps.append(sg)
            if sg.action in ("Pickup", "Put"):
                st.held = sg.object if sg.action == "Pickup" else None
            st.index += 1
            st.attempt = 1
        else:
            st.failures += 1
            self.tries[str(sg)] = self.tries.get(str(sg), 0) + 1
            if st.failures >= self.limits.max_failures:
                return self._finish(False, f"too many failed steps ({st.failures})")
        todo = self._remaining(f"{sg} {'succeeded' if view.success else 'failed'}")
        if todo is None:
            self.context.emit(Notice(level="error", message="the model's answer holds no subgoals"))
            return self._finish(False, "answer unusable")
        self._revise(todo)
        if not self.todo:
            return self._finish(True, "plan completed")
        if self.tries.get(str(self.todo[0]), 0) > self.limits.max_retries:
            return self._finish(
                False, f"{self.todo[0]} failed {self.tries[str(self.todo[0])]} times"
            )
        if not view.success and self.todo[0] == sg:
            st.attempt += 1
            st.redos += 1
        return True

    # -- helpers -------------------------------------------------------------------------------
    def _finish(self, completed: bool, reason: str) -> bool:
        self.state.finished, self.state.completed, self.state.stop_reason = True, completed, reason
        return False

    def _remaining(self, last: str) -> list[Subgoal] | None:
        """The subgoals the model says remain: ``[]`` when it says none do, ``None`` when its
        answer holds neither subgoals nor that."""
        st = self.state
        done = st.completed_steps
        reply = self.ask(
            "tp",
            NEXT_STEPS,
            {
                **vocabulary_variables(self.vocab),
                "instruction": st.instruction,
                "done": "\n".join(f"{i}. {s}" for i, s in enumerate(done, 1)) or "(none)",
                "last": last,
                "observed": ", ".join(sorted(st.observed)) or "(nothing yet)",
            },
        )
        try:
            steps = parse_plan(reply, self.vocab.actions, self.grounder).subgoals
        except PlanParseError:
            return [] if _NOTHING_LEFT.search(reply) else None
        # A model may restate the steps already done before the rest: read from after them.
        if done and steps[: len(done)] == done:
            steps = steps[len(done) :]
        return steps

    def _revise(self, todo: list[Subgoal]) -> None:
        """A new plan version when the answer changes what remains."""
        st = self.state
        assert st.plan is not None
        if todo == self.todo[1:] or todo == self.todo:
            self.todo = todo
            return
        changes = describe_changes(self.todo, todo, offset=st.index)
        self.todo = todo
        st.replans += 1
        st.plan = Plan(
            version=st.plan.version + 1,
            subgoals=[*st.completed_steps, *todo],
            reason=f"the remaining steps changed after step {st.steps}",
        )
        self.context.emit(PlanEvent(plan=st.plan, changes=changes, start_index=st.index))


def main() -> None:
    from workbench.session.export import load_export
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instruction", default="Put a washed apple in the fridge")
    ap.add_argument("--scene", default="kitchen-v1")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()

    out = args.out or Path(tempfile.mkdtemp(prefix="workbench-example-"))
    config = EpisodeConfig(
        scene=args.scene,
        instruction=args.instruction,
        variant=f"{Path(__file__).resolve()}:StepwisePlanner",
    )
    result = EpisodeRunner(config, session_dir=out).run()

    for e in load_export(out / "session.json").events:
        if e.kind == "plan":
            print(f"plan v{e.plan.version}: " + "; ".join(str(s) for s in e.plan.subgoals))
        elif e.kind == "subgoal_finished":
            print(f"  step {e.index + 1}: {e.subgoal} {'ok' if e.success else 'failed'}")
    print(
        f"success: {result['success']}  model calls: {result['llm_calls']}  "
        f"goal: {result['goal_conditions']}"
    )
    print(f"session: {out}")


if __name__ == "__main__":
    main()
