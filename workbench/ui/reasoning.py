"""The Reasoning panel: self-QA as the model writes it, the subgoals, plan versions, VSR cards.

Everything here is called from the app's render thread only. Streamed text is kept small on the
wire: each complete line of a model's reply is frozen into its own Markdown element the moment
its newline arrives, and only the unfinished last line (the live tail) is re-sent.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from workbench.ui.camera import thumbnail
from workbench.ui.text import STATUS_ICONS, code, escape, line_markdown, shorten, yes_no

PLANNING_PURPOSES = frozenset({"std", "cot", "tp"})
"""LLM calls shown in the Self-QA section; the others (validity, feedback, replan) go to a VSR card."""

PURPOSE_TITLES = {
    "std": "Socratic Task Decomposer",
    "cot": "Chain of thought",
    "tp": "Task Planner",
    "validity": "Validity check",
    "feedback": "Feedback",
    "replan": "Re-plan",
}

_TAIL_ORDER = 1e9


def condition_text(c: dict[str, Any]) -> str:
    """One explicit goal condition in words: ``RedBlock in/on RedBox``, ``Ball against Drawer``."""
    obj = str(c.get("object", "?"))
    if c.get("parent"):
        state = f" ({c['state']})" if c.get("state") else ""
        return f"{obj}{state} in/on {c['parent']}"
    if c.get("near"):
        return f"{obj} against {c['near']}"
    if c.get("state"):
        return f"{obj} {c['state']}"
    return obj


class StreamedText:
    """A model reply inside ``container``: one element per finished line plus a live tail."""

    def __init__(self, gui: Any, container: Any) -> None:
        self.gui = gui
        self.container = container
        self.text = ""
        self._buf = ""
        self._lines: list[Any] = []
        self._tail: Any = None
        self._dirty = False
        self.finished = False

    def feed(self, piece: str) -> None:
        self.text += piece
        self._buf += piece
        self._dirty = True

    def flush(self) -> None:
        """Freeze finished lines and re-send the tail (call once per render pass)."""
        if not self._dirty:
            return
        self._dirty = False
        *complete, rest = self._buf.split("\n")
        self._buf = rest
        with self.container:
            for line in complete:
                self._freeze(line)
            if self.finished:
                self._freeze(rest)
                self._buf = ""
                if self._tail is not None:
                    self._tail.remove()
                    self._tail = None
                return
            tail = escape(rest) + " ▍"
            if self._tail is None:
                self._tail = self.gui.add_markdown(tail, order=_TAIL_ORDER)
            else:
                self._tail.content = tail

    def _freeze(self, line: str) -> None:
        if line.strip():
            self._lines.append(
                self.gui.add_markdown(line_markdown(line), order=len(self._lines) + 1)
            )

    def finish(self, full_text: str | None) -> None:
        """The call is over: ``full_text`` (the response) replaces a stream that differs."""
        if full_text is not None and full_text.strip() != self.text.strip():
            for h in self._lines:
                h.remove()
            self._lines.clear()
            self.text = full_text
            self._buf = full_text
        self.finished = True
        self._dirty = True
        self.flush()

    @property
    def line_count(self) -> int:
        return len(self._lines)


@dataclass
class _Row:
    index: int | None
    """Position in the current plan; ``None`` for a revised (replaced) step kept as history."""
    subgoal: str
    status: str = "pending"
    note: str = ""
    number: int = 0


class VsrCard:
    """One VSR exchange: the frame, the validity verdict, the feedback and the revision."""

    def __init__(
        self,
        gui: Any,
        container: Any,
        index: int,
        subgoal: str,
        frame: np.ndarray | None,
        detections: list[Any],
        hidden_reason: str | None,
    ) -> None:
        self.gui = gui
        self.index = index
        with container:
            self.folder = gui.add_folder(f"VSR · step {index + 1} · {subgoal}")
        with self.folder:
            if frame is not None:
                self.image = gui.add_image(thumbnail(frame, detections), format="jpeg", order=0)
            head = f"❌ {code(subgoal)} failed"
            if hidden_reason:
                head += f" · simulator (hidden from the planner): {code(hidden_reason)}"
            self.head = gui.add_markdown(head, order=1)
            self.verdict = gui.add_markdown("_checking validity…_", order=2)
            self.feedback: Any = None
            self.decision: Any = None
            self.live = gui.add_markdown("", order=_TAIL_ORDER, visible=False)
        self.text = ""
        """The reply being streamed into the card."""
        self.pending: str | None = None
        """Streamed text not yet shown."""

    def stream(self, purpose: str, text: str) -> None:
        tail = text[-300:]
        self.live.content = f"_{PURPOSE_TITLES.get(purpose, purpose)}, writing:_ {escape(tail)} ▍"
        self.live.visible = True

    def end_stream(self) -> None:
        self.live.visible = False
        self.live.content = ""

    def set_verdict(self, e: Any) -> None:
        word = "✅ valid" if e.valid else "⛔ invalid"
        self.verdict.content = (
            f"**Validity:** {word} · target visible: {yes_no(e.target_visible)} · "
            f"action feasible: {yes_no(e.feasible)} · object observed before: {yes_no(e.object_observed)}  \n"
            f"_{escape(e.reason)}_"
        )

    def set_feedback(self, e: Any) -> None:
        if e.pairs:
            body = "  \n".join(
                f"**Q{i}.** {escape(p.question)}  \n**A{i}.** {escape(p.answer)}"
                for i, p in enumerate(e.pairs, 1)
            )
        else:
            body = escape(e.raw.strip())
        with self.folder:
            self.feedback = self.gui.add_markdown(f"**Feedback:**  \n{body}", order=3)

    def set_decision(self, markdown: str) -> None:
        with self.folder:
            if self.decision is None:
                self.decision = self.gui.add_markdown(markdown, order=4)
            else:
                self.decision.content = markdown

    def remove(self) -> None:
        self.folder.remove()


class ReasoningPanel:
    """Builds its sections in the current GUI container; :meth:`handle` takes every event."""

    def __init__(self, gui: Any) -> None:
        self.gui = gui
        self.header = gui.add_markdown("_Type an instruction in **Run** and press **Plan**._")
        self.subgoal_folder = gui.add_folder("Subgoals")
        with self.subgoal_folder:
            self.subgoal_md = gui.add_markdown("_no plan yet_")
        self.vsr_folder = gui.add_folder("VSR")
        with self.vsr_folder:
            self.vsr_empty = gui.add_markdown("_no failed step yet_", order=-1)
        self.qa_folder = gui.add_folder("Self-QA")
        with self.qa_folder:
            self.qa_empty = gui.add_markdown("_no self-questioning yet_", order=-1)
        self.plans_folder = gui.add_folder("Plan versions", expand_by_default=False)
        with self.plans_folder:
            self.plans_empty = gui.add_markdown("_no plan yet_", order=-1)
        self.session_dir: Path | None = None
        self._dynamic: list[Any] = []
        self._turns: dict[int, tuple[str, StreamedText | None, Any]] = {}
        self._rows: list[_Row] = []
        self._cards: list[VsrCard] = []
        self._last_failure: Any = None
        self._instruction = ""
        self._goal = ""
        self._result = ""
        self.plan_versions = 0

    # -- lifecycle -------------------------------------------------------------------------
    def clear(self) -> None:
        for h in self._dynamic:
            h.remove()
        for c in self._cards:
            c.remove()
        self._dynamic.clear()
        self._cards.clear()
        self._turns.clear()
        self._rows.clear()
        self._last_failure = None
        self._instruction = self._goal = self._result = ""
        self.plan_versions = 0
        self.qa_empty.visible = self.vsr_empty.visible = self.plans_empty.visible = True
        self.subgoal_md.content = "_no plan yet_"
        self.header.content = "_Type an instruction in **Run** and press **Plan**._"

    def _render_header(self) -> None:
        parts = [f"**Instruction:** {escape(self._instruction)}"] if self._instruction else []
        if self._goal:
            parts.append(self._goal)
        if self._result:
            parts.append(self._result)
        self.header.content = (
            "  \n".join(parts) or "_Type an instruction in **Run** and press **Plan**._"
        )

    def flush(self) -> None:
        """Re-send the live tails that changed since the last pass."""
        for purpose, stream, card in self._turns.values():
            if stream is not None:
                stream.flush()
            elif card is not None and card.pending is not None:
                card.stream(purpose, card.pending)
                card.pending = None

    # -- events ----------------------------------------------------------------------------
    def handle(self, e: Any) -> None:
        fn = getattr(self, f"_on_{e.kind}", None)
        if fn is not None:
            fn(e)

    def _on_episode(self, e: Any) -> None:
        self.clear()
        self.session_dir = Path(e.session_dir)
        self._instruction = e.instruction
        self._render_header()

    def _on_world(self, e: Any) -> None:
        if e.reset:
            self.clear()

    def _on_goal(self, e: Any) -> None:
        g = e.goal
        extra = "; ".join(condition_text(c) for c in g.get("conditions") or [])
        alfred = any(g.get(k) for k in ("parent_target", "mrecep_target", "toggle_target"))
        if extra and not alfred:  # a goal of explicit conditions only (the tabletop's)
            self._goal = f"**Goal ({escape(e.source)}):** {escape(extra)}"
            self._render_header()
            return
        bits = [
            g.get("task_type", ""),
            g.get("object_target", "") + (" (sliced)" if g.get("object_sliced") else ""),
        ]
        if g.get("mrecep_target"):
            bits.append(f"in {g['mrecep_target']}")
        if g.get("parent_target"):
            bits.append(f"→ {g['parent_target']}")
        if g.get("toggle_target"):
            bits.append(f"under {g['toggle_target']}")
        text = " ".join(b for b in bits if b) + (f"; {extra}" if extra else "")
        self._goal = f"**Goal ({escape(e.source)}):** {escape(text)}"
        self._render_header()

    def _on_llm_request(self, e: Any) -> None:
        title = PURPOSE_TITLES.get(e.purpose, e.purpose)
        if e.purpose in PLANNING_PURPOSES:
            self.qa_empty.visible = False
            with self.qa_folder:
                folder = self.gui.add_folder(f"{title} ({e.template} {e.template_hash[:8]})")
            self._dynamic.append(folder)
            self._turns[e.call_id] = (e.purpose, StreamedText(self.gui, folder), folder)
        else:
            card = self._current_card()
            card.pending = None
            card.text = ""
            self._turns[e.call_id] = (e.purpose, None, card)

    def _on_llm_chunk(self, e: Any) -> None:
        turn = self._turns.get(e.call_id)
        if turn is None:
            return
        _, stream, card = turn
        if stream is not None:
            stream.feed(e.text)
        elif card is not None:
            card.text += e.text
            card.pending = card.text

    def _on_llm_response(self, e: Any) -> None:
        turn = self._turns.pop(e.call_id, None)
        if turn is None:
            return
        _, stream, holder = turn
        if stream is not None:
            stream.finish(e.text)
            tokens = e.prompt_tokens + e.completion_tokens
            with holder:  # removed with its folder
                self.gui.add_markdown(
                    f"<sub>{escape(e.model)} · {tokens} tokens{' (est.)' if e.tokens_estimated else ''} · "
                    f"{e.latency_s * 1000:.0f} ms</sub>",
                    order=_TAIL_ORDER + 1,
                )
        else:
            holder.pending = None
            holder.end_stream()

    def _on_llm_error(self, e: Any) -> None:
        turn = self._turns.pop(e.call_id, None)
        if turn is None:
            return
        _, stream, holder = turn
        if stream is not None:
            stream.finish(None)
            with holder:  # removed with its folder
                self.gui.add_markdown(
                    f"⚠️ **call failed:** {escape(e.error)}", order=_TAIL_ORDER + 1
                )
        else:
            holder.pending = None
            holder.end_stream()
            holder.set_decision(f"⚠️ **{escape(e.purpose)} call failed:** {escape(e.error)}")

    def _on_plan(self, e: Any) -> None:
        plan = e.plan
        self.plan_versions = plan.version
        k = e.start_index
        if plan.version == 1:
            self._rows = [_Row(i, str(sg)) for i, sg in enumerate(plan.subgoals)]
        else:
            kept = [r for r in self._rows if r.index is None or r.index < k]
            for r in self._rows:
                if r.index is not None and r.index >= k and r.status == "failed":
                    r.index, r.status = None, "revised"
                    r.note = (
                        r.note + " · " if r.note else ""
                    ) + f"replaced in plan v{plan.version}"
                    kept.append(r)
            kept.sort(key=lambda r: r.number)
            self._rows = kept + [_Row(i, str(sg)) for i, sg in enumerate(plan.subgoals) if i >= k]
        for n, r in enumerate(self._rows):
            r.number = n
        self._render_rows()
        self.plans_empty.visible = False
        if plan.version == 1:
            head = f"**v1** · initial plan · {len(plan.subgoals)} subgoals"
            changes = ""
        else:
            head = f"**v{plan.version}** · {escape(plan.reason)} · resumes at step {k + 1}"
            changes = "  \n" + "  \n".join(f"• {escape(c)}" for c in e.changes)
        steps = "  \n".join(
            f"{i}. {code(str(sg))}{' ←' if plan.version > 1 and i == k + 1 else ''}"
            for i, sg in enumerate(plan.subgoals, 1)
        )
        warn = "".join(f"  \n⚠️ {escape(w)}" for w in e.warnings)
        with self.plans_folder:
            self._dynamic.append(
                self.gui.add_markdown(f"{head}{changes}  \n{steps}{warn}", order=-plan.version)
            )

    def _row(self, index: int) -> _Row | None:
        return next((r for r in self._rows if r.index == index), None)

    def _render_rows(self) -> None:
        if not self._rows:
            self.subgoal_md.content = "_no plan yet_"
            return
        lines = ["| # | subgoal | status |", "|---|---|---|"]
        for r in self._rows:
            num = "" if r.index is None else str(r.index + 1)
            sg = code(r.subgoal)
            if r.status == "revised":
                sg = f"~~{sg}~~"
            note = f"<br><sub>{escape(r.note)}</sub>" if r.note else ""
            word = f"**{r.status}**" if r.status == "running" else r.status
            status = f"{STATUS_ICONS[r.status]}&nbsp;{word}"
            lines.append(f"| {num} | {sg}{note} | {status} |")
        self.subgoal_md.content = "\n".join(lines)

    def _on_subgoal_started(self, e: Any) -> None:
        r = self._row(e.index)
        if r is not None:
            r.status = "running"
            if e.attempt > 1:
                r.note = f"attempt {e.attempt}"
            self._render_rows()

    def _on_failure_injected(self, e: Any) -> None:
        for r in self._rows:
            if r.status == "running":
                r.note = f"⚡ injected {e.failure.kind}: {e.failure.detail}"
        self._render_rows()

    def _on_subgoal_finished(self, e: Any) -> None:
        r = self._row(e.index)
        if r is not None:
            r.status = "done" if e.success else "failed"
            if not e.success:
                extra = f"simulator: {e.reason}" + (f" — {e.message}" if e.message else "")
                r.note = (r.note + " · " if r.note else "") + shorten(extra, 120)
            self._render_rows()
        if not e.success:
            self._last_failure = e

    def _new_card(self) -> VsrCard:
        from workbench.ui.camera import load_frame

        f = self._last_failure
        index = f.index if f else 0
        subgoal = str(f.subgoal) if f else "?"
        obs = f.observation if f else None
        frame = load_frame(self.session_dir, obs.frame_path if obs else None)
        dets = list(obs.detections) if obs else []
        self.vsr_empty.visible = False
        card = VsrCard(
            self.gui, self.vsr_folder, index, subgoal, frame, dets, f.reason if f else None
        )
        self._cards.append(card)
        self._last_failure = None
        return card

    def _current_card(self) -> VsrCard:
        """The card of the latest failure (a new one if a step failed since the last card)."""
        if self._last_failure is not None or not self._cards:
            return self._new_card()
        return self._cards[-1]

    def _card_for(self, index: int) -> VsrCard:
        return self._current_card()

    def _on_validity(self, e: Any) -> None:
        self._card_for(e.index).set_verdict(e)

    def _on_redo(self, e: Any) -> None:
        self._card_for(e.index).set_decision(
            f"**Decision:** redo {code(str(e.subgoal))} (attempt {e.attempt}) — looks like a controller hiccup"
        )

    def _on_feedback(self, e: Any) -> None:
        self._card_for(e.index).set_feedback(e)

    def _on_revision(self, e: Any) -> None:
        changes = "  \n".join(f"• {escape(c)}" for c in e.changes)
        self._card_for(e.index).set_decision(
            f"**Revision:** plan v{e.from_version} → v{e.to_version}  \n{changes}"
        )

    def _on_episode_finished(self, e: Any) -> None:
        verdict = {True: "✅ **succeeded**", False: "❌ **failed**"}.get(
            e.success, "❔ **not confirmed**"
        )
        goal = f", goal conditions {e.goal.satisfied}/{e.goal.total}" if e.goal else ""
        self._result = (
            f"**Result:** {verdict} — {escape(e.stop_reason)}; {e.steps} steps, {e.replans} re-plans, "
            f"{e.redos} redos, {e.llm_calls} LLM calls{goal}"
            + (f" ({escape(e.goal_source)} goal)" if e.goal_source else "")
            + (f"  \n{escape(e.unconfirmed)}" if e.unconfirmed else "")
        )
        self._render_header()

    # -- introspection for tests -------------------------------------------------------------
    @property
    def rows(self) -> list[tuple[str, str]]:
        return [(r.subgoal, r.status) for r in self._rows]

    @property
    def cards(self) -> list[VsrCard]:
        return list(self._cards)
