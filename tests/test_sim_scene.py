"""Scene files: every scene loads; a broken file is a SceneFileError naming the field."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from workbench.core.errors import ConfigError, SceneFileError
from workbench.core.paths import checkout_root, shipped_dir
from workbench.sim import (
    SCENES,
    is_scene_file,
    kind_of,
    load_scene_file,
    load_world,
    scene_file,
    scenes_dir,
    use_scene,
)
from workbench.sim.household import rules
from workbench.sim.household.schema import DEFAULT_MODELS

SCENE_FILES = sorted(p for p in scenes_dir().glob("*.yaml"))


@pytest.mark.parametrize("path", SCENE_FILES, ids=lambda p: p.name)
def test_every_scene_file_loads(path: Path) -> None:
    spec = load_scene_file(path)
    if not path.name.startswith("_"):
        assert spec.id == path.stem
    assert spec.furniture and spec.objects and spec.rules


@pytest.mark.parametrize("scene_id", SCENES.keys())
def test_every_registered_scene_has_a_file(scene_id: str) -> None:
    assert (scenes_dir() / f"{SCENES.get(scene_id).file}.yaml").is_file()


def test_kitchen_contents() -> None:
    spec = load_scene_file(scenes_dir() / "kitchen-v1.yaml")
    ftypes = [f.type for f in spec.furniture]
    for t in (
        "Fridge",
        "Microwave",
        "Sink",
        "SinkBasin",
        "Faucet",
        "DiningTable",
        "CoffeeMachine",
        "GarbageCan",
        "SideTable",
        "DeskLamp",
        "Shelf",
    ):
        assert t in ftypes, t
    assert (
        ftypes.count("StoveBurner") >= 2
        and ftypes.count("Cabinet") >= 2
        and ftypes.count("CounterTop") >= 2
    )
    assert ftypes.count("Drawer") >= 1
    fridge = next(f for f in spec.furniture if f.type == "Fridge")
    assert fridge.articulation.joint == "revolute" and len(fridge.shelves) >= 2
    assert next(f for f in spec.furniture if f.type == "Drawer").articulation.joint == "prismatic"
    otypes = [o.type for o in spec.objects]
    assert len(set(otypes)) >= 20
    for t in ("Apple", "Potato", "Mug", "Fork", "Spoon", "SaltShaker"):
        assert otypes.count(t) >= 2, t
    for o in spec.objects:
        assert rules.is_pickupable(o.type)
    assert all(t in rules.SCENE_TYPES for t in ftypes)


def _write(tmp_path: Path, data: dict) -> Path:
    p = tmp_path / "broken.yaml"
    p.write_text(yaml.safe_dump(data), encoding="utf-8")
    return p


@pytest.fixture
def base_data() -> dict:
    return yaml.safe_load((scenes_dir() / "kitchen-v1.yaml").read_text())


@pytest.mark.parametrize(
    ("mutate", "needles"),
    [
        (
            lambda d: d["room"].update(colour=[1, 1, 1]),
            ["room.colour", "unknown field", "wall_height"],
        ),
        (
            lambda d: d["furniture"][0]["articulation"].update(joint="hinged"),
            ["furniture[0].articulation.joint", "'revolute' or 'prismatic'"],
        ),
        (lambda d: d["furniture"][0].update(model="igloo"), ["furniture[0].model", "'cabinet'"]),
        (
            lambda d: d["objects"][0].update(candidates=["Fridge_9"]),
            ["objects[0].candidates[0]", "Fridge_9"],
        ),
        (
            lambda d: d["objects"][0].update(candidates=["Cabinet_1"]),
            ["objects[0].candidates[0]", "does not accept Apple"],
        ),
        (lambda d: d["objects"][1].update(id="Apple_1"), ["objects[1].id", "duplicate"]),
        (
            lambda d: d["furniture"][0].pop("articulation"),
            ["furniture[0].articulation", "openable"],
        ),
        (lambda d: d["objects"][0].update(type="Banana"), ["objects[0].type", "Banana"]),
        (lambda d: d["objects"][0].update(type="Unicorn"), ["objects[0].type", "Unicorn"]),
        (lambda d: d.pop("room"), ["room", "missing"]),
        (lambda d: d["furniture"][0].update(size=[0.8, -1, 1.8]), ["furniture[0].size"]),
        (
            lambda d: d["randomisation"]["agent_start"].update(x=[3, 1]),
            ["agent_start.x", "low end"],
        ),
        (lambda d: d["objects"][0].update(weights=[1]), ["objects[0].weights"]),
    ],
)
def test_broken_scene_names_the_field(
    tmp_path: Path, base_data: dict, mutate, needles: list[str]
) -> None:
    mutate(base_data)
    path = _write(tmp_path, base_data)
    with pytest.raises(SceneFileError) as err:
        load_scene_file(path)
    msg = str(err.value)
    assert str(path) in msg
    for n in needles:
        assert n in msg, (n, msg)


def test_object_type_without_a_model_is_a_scene_error(tmp_path: Path, base_data: dict) -> None:
    from workbench.sim.household.assets import NO_MODEL
    from workbench.sim.household.world import KitchenWorld

    missing = sorted(NO_MODEL)[0]
    base_data["objects"][0].update(type=missing, candidates=["DiningTable_1"])
    path = _write(tmp_path, base_data)
    with pytest.raises(SceneFileError, match=rf"objects\[0\]\.type.*no model for '{missing}'"):
        KitchenWorld(load_scene_file(path))


def test_bad_yaml_names_the_line(tmp_path: Path) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text("id: x\nroom: [1, 2\n", encoding="utf-8")
    with pytest.raises(SceneFileError, match="line"):
        load_scene_file(p)


def test_yaml_on_key_is_not_a_boolean() -> None:
    text = (scenes_dir() / "_template.yaml").read_text(encoding="utf-8")
    assert "initial: {open: false, on: false}" in text
    spec = load_scene_file(scenes_dir() / "_template.yaml")
    assert spec.furniture[0].initial.on is False and spec.furniture[0].initial.open is False


def test_unknown_scene_id_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="kitchen-v1"):
        load_world("no-such-scene")


def test_scenes_dir_env_override(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, base_data: dict
) -> None:
    monkeypatch.setenv("WORKBENCH_SCENES_DIR", str(tmp_path))
    assert scenes_dir() == tmp_path
    base_data["id"] = "other-id"
    (tmp_path / "kitchen-v1.yaml").write_text(yaml.safe_dump(base_data), encoding="utf-8")
    with pytest.raises(SceneFileError, match="does not match"):
        load_world("kitchen-v1")


def test_default_models_cover_kitchen_types() -> None:
    spec = load_scene_file(scenes_dir() / "kitchen-v1.yaml")
    for f in spec.furniture:
        assert f.model == DEFAULT_MODELS[f.type]


def test_a_scene_file_is_read_by_the_schema_of_its_kind(tmp_path: Path, base_data: dict) -> None:
    spec = load_scene_file(_write(tmp_path, {**base_data, "kind": "household"}))
    assert spec.kind == "household" and spec.id == "kitchen-v1"
    with pytest.raises(SceneFileError, match=r"field 'kind'.*'spaceship'.*household, tabletop"):
        load_scene_file(_write(tmp_path, {**base_data, "kind": "spaceship"}))
    with pytest.raises(SceneFileError, match=r"furniture\[0\]\.position': unknown field"):
        load_scene_file(_write(tmp_path, {**base_data, "kind": "tabletop"}))


def test_a_scene_of_another_kind_than_registered_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    tabletop = yaml.safe_load((scenes_dir() / "tabletop-ur5e-v1.yaml").read_text())
    (tmp_path / "kitchen-v1.yaml").write_text(
        yaml.safe_dump({**tabletop, "id": "kitchen-v1"}), encoding="utf-8"
    )
    monkeypatch.setenv("WORKBENCH_SCENES_DIR", str(tmp_path))
    with pytest.raises(SceneFileError, match=r"'tabletop', but 'kitchen-v1' is registered as"):
        load_world("kitchen-v1")


@pytest.fixture
def own_scenes(monkeypatch: pytest.MonkeyPatch) -> None:
    """Scenes of one's own registered by a test are gone after it."""
    monkeypatch.setattr(SCENES, "_entries", dict(SCENES._entries))


@pytest.mark.parametrize("kind_file", ["kitchen-v1", "tabletop-ur5e-v1"])
def test_a_scene_file_of_ones_own_is_registered_under_its_id(
    tmp_path: Path, own_scenes: None, kind_file: str
) -> None:
    data = yaml.safe_load((scenes_dir() / f"{kind_file}.yaml").read_text())
    path = tmp_path / "room.yaml"
    path.write_text(yaml.safe_dump({**data, "id": "my-room-v1"}), encoding="utf-8")
    assert is_scene_file(str(path)) and is_scene_file("room.yml") and not is_scene_file(kind_file)
    assert use_scene(str(path)) == "my-room-v1"
    assert use_scene(str(path)) == "my-room-v1", "registering the same file twice is a no-op"
    assert SCENES.get("my-room-v1").path == path.resolve()
    assert scene_file("my-room-v1") == path.resolve()
    assert kind_of("my-room-v1") is kind_of(kind_file)
    world = load_world("my-room-v1")
    try:
        assert world.scene_id == "my-room-v1"
        assert world.vocabulary().object_types
    finally:
        world.close()


def test_a_scene_file_of_ones_own_is_validated_and_keeps_its_own_id(
    tmp_path: Path, own_scenes: None, base_data: dict
) -> None:
    with pytest.raises(SceneFileError, match=r"field 'id': 'kitchen-v1' is already a scene"):
        use_scene(str(_write(tmp_path, base_data)))
    assert use_scene(str(scenes_dir() / "kitchen-v1.yaml")) == "kitchen-v1"
    assert SCENES.get("kitchen-v1").path is None, "a shipped scene's own file is that scene"
    base_data["id"] = "my-room-v1"
    del base_data["description"]
    with pytest.raises(SceneFileError, match=r"broken.yaml: field 'description'"):
        use_scene(str(_write(tmp_path, base_data)))
    with pytest.raises(SceneFileError, match="cannot read scene file"):
        use_scene(str(tmp_path / "missing.yaml"))
    with pytest.raises(ConfigError, match="unknown scene 'moon-v1'"):
        use_scene("moon-v1")
    assert "my-room-v1" not in SCENES


def test_shipped_data_is_read_from_the_checkout() -> None:
    root = Path(__file__).resolve().parents[1]
    assert checkout_root() == root
    assert shipped_dir("scenes") == root / "scenes" == scenes_dir()
    assert shipped_dir("prompts") == root / "prompts"
