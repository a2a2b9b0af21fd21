"""The browser workbench (a viser app) over a live session.

Public surface: :class:`workbench.ui.app.WorkbenchApp` (build the GUI on a viser server and keep
it in step with a :class:`workbench.session.live.LiveSession`) and ``workbench serve``
(:mod:`workbench.ui.cli`). Nothing here touches pybullet: commands go to the live session's
runner thread, and everything shown comes from the events it publishes.
"""
