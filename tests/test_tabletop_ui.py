"""The tabletop in the browser workbench, driven from Python (a real viser server, no browser):
the UR5e drawn from its URDF moves with the motion frames, the wrist view shows beside the
overview, objects and lids are frames of their own."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import viser
from ui_support import wait_for

from workbench.prompts import default_prompts_dir
from workbench.session.live import LiveConfig, LiveSession
from workbench.ui.app import WorkbenchApp


def test_the_arm_moves_grasps_and_places_in_the_3d_view(tmp_path: Path) -> None:
    prompts = tmp_path / "prompts"
    shutil.copytree(default_prompts_dir(), prompts)
    live = LiveSession(
        LiveConfig(
            scene="tabletop-ur5e-v1",
            seed=0,
            sessions_root=tmp_path / "sessions",
            prompts_dir=str(prompts),
            speed=10.0,
        )
    )
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    app = WorkbenchApp(live, server=server)
    try:
        live.start()
        assert live.wait_ready(120)
        app.wait_idle()
        view = app.scene_view
        assert "ur5e" in view._robots, "the robot is drawn from its URDF"
        frame, urdf, names, last = view._robots["ur5e"]
        assert {"shoulder_pan_joint", "finger_left_joint"} <= set(names)
        assert ("RedBox_1", "lid") in view._links and ("RedBlock_1", "base") in view._links
        assert app.camera.wrist_shown >= 1 and app.camera.wrist.visible
        seen: list[dict[str, float]] = []
        real = view._set_robot

        def spy(instance: str, values: dict) -> bool:
            ok = real(instance, values)
            if ok:
                seen.append(dict(view._robots[instance][3]))
            return ok

        view._set_robot = spy
        app.run_panel.instruction.value = "Put the red block on the plate"
        app.run_panel.plan_button.value = True
        wait_for(lambda: app.run_panel.status.value == "ready", what="a plan")
        app.run_panel.run_button.value = True
        wait_for(
            lambda: app.run_panel.status.value in ("succeeded", "failed"), what="the run to end"
        )
        app.wait_idle()
        assert app.run_panel.status.value == "succeeded", app.run_panel.detail.content
        assert app.counts["motion"] > 20 and view.pose_updates > 0
        pans = {round(v["shoulder_pan_joint"], 2) for v in seen}
        grips = {round(v["finger_left_joint"], 3) for v in seen}
        assert len(pans) > 10, "the arm swings in the view"
        assert min(grips) < 0.03 < max(grips), "the gripper closes and opens in the view"
        block = view._links[("RedBlock_1", "base")]
        plate = next(p.position for p in live.geometry.parts if p.instance == "Plate_1")
        assert (
            np.linalg.norm(np.asarray(block.pose.translation())[:2] - np.asarray(plate)[:2]) < 0.1
        )
        assert app.camera.wrist_shown >= 2
        assert "RedBlock in/on Plate" in app.reasoning._goal, "the goal shows its conditions"
    finally:
        live.close()
        app.close()
