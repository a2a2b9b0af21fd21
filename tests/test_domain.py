"""The one table of ALFRED's domain facts, and the layers that read it."""

from __future__ import annotations

from importlib import resources

import pytest
import yaml

from workbench.core.errors import ConfigError
from workbench.domain import ALFRED, load_domain


def _table() -> dict:
    text = resources.files("workbench.domain").joinpath("alfred.yaml").read_text("utf-8")
    return yaml.safe_load(text)


def test_the_table_settles_what_alfred_says() -> None:
    assert "Laptop" in ALFRED.openable and "Laptop" not in ALFRED.toggleable
    for table in ("CounterTop", "DiningTable", "CoffeeTable", "SideTable"):
        assert "PaperTowelRoll" not in ALFRED.accepts[table]
        assert {"PaperTowel", "ToiletPaperRoll"} <= ALFRED.accepts[table]
        assert not {"Pillow", "Plunger"} & ALFRED.accepts[table]
    assert ALFRED.sliced["Apple"] == "AppleSliced" and ALFRED.source_of_sliced("BreadSliced")
    assert ALFRED.changeable("Heat") >= {"Potato", "PotatoSliced", "Mug"}
    assert ALFRED.state_changes["Cool"].receptacle == "Fridge"
    assert len(ALFRED.objects) == 108


def test_every_layer_reads_the_same_table() -> None:
    from workbench.language import affordances, lexicon
    from workbench.planner.grounding import SYNONYMS, Grounder
    from workbench.sim.household import rules

    assert rules.PICKUPABLE is ALFRED.pickupable is affordances.PICKUPABLE
    assert rules.RECEPTACLE_ACCEPTS is ALFRED.accepts is affordances.ACCEPTS
    assert lexicon.SYNONYMS is ALFRED.synonyms
    assert SYNONYMS["refrigerator"] == ALFRED.synonyms["refrigerator"] == ("Fridge",)
    assert Grounder(["Fridge", "CoffeeMachine"]).ground("the coffee maker").type == "CoffeeMachine"


def test_a_broken_table_names_the_field() -> None:
    data = _table()
    with pytest.raises(ConfigError, match=r"alfred.yaml: field 'colour'"):
        load_domain(yaml.safe_dump({**data, "colour": "red"}))
    del data["accepts"]
    with pytest.raises(ConfigError, match=r"field 'accepts'"):
        load_domain(yaml.safe_dump(data))
    bad = {**_table(), "names": [{"Cup": "cup", "Mug": "mug"}]}
    with pytest.raises(ConfigError, match=r"names\.0"):
        load_domain(yaml.safe_dump(bad))
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_domain("objects: [")
