# kitchen-v1 — a one-room ALFRED-style kitchen (see scenes/_template.yaml for every field).
#
# Goal:          any ALFRED household task (Pick, Examine, Clean, Heat, Cool, Pick Two, Stack).
# Objects:       25 pickupable types (x2 for Apple, Potato, Mug, Fork, Spoon, SaltShaker),
#                sliceable food pre-cut into 3 pieces each, 25 furniture pieces and appliances.
# Randomisation: each object's receptacle is drawn from its candidates (some are closed
#                cabinets, drawers or the fridge), its spot in the receptacle and its yaw;
#                the agent's start pose.
# Success:       evaluated per task type by the world's goal checker (ALFRED's conditions).
#
# Layout (metres, x east, y north): counters along the north wall (fridge, counter with
# cabinets/drawer under it, coffee machine and microwave on it, sink, counter with four burners),
# a dining table in the middle, a side table with a desk lamp and a shelf on the east wall,
# a garbage can on the west wall.

id: kitchen-v1
description: >-
  A kitchen with a fridge, microwave, sink, stove, cabinets, drawers, counters, a dining table,
  a coffee machine, a garbage can and a side table with a desk lamp.

rules:
  - You can hold only one object at a time; put it down before picking up another.
  - To slice something you must hold a Knife or a ButterKnife; put the knife down before picking up a slice.
  - The microwave heats what is inside it when it is switched on with its door closed.
  - The fridge cools what is inside it when its door is closed.
  - An object in the sink basin gets clean when the faucet is switched on.
  - Openable receptacles (fridge, microwave, cabinets, drawers) must be open to put things in or take things out.
  - To look at an object under a lamp, hold the object and switch the lamp on.

room:
  width: 6.0
  depth: 5.0
  wall_height: 2.4

agent:
  radius: 0.2
  camera_height: 1.5
  reach: 1.5

randomisation:
  agent_start: {x: [1.5, 4.5], y: [0.5, 1.3], yaw_deg: [50, 130]}
  object_yaw_deg: [-10, 10]
  dirty_probability: 0.0

furniture:
  # --- north wall, fronts facing south (-y) -------------------------------------------------
  - {type: Fridge, id: Fridge_1, position: [0.5, 4.62, 0.0], facing_deg: -90, size: [0.8, 0.72, 1.8],
     color: [0.92, 0.93, 0.95], articulation: {joint: revolute, hinge: left, max_deg: 90},
     shelves: [0.6, 1.15]}
  - {type: CounterTop, id: CounterTop_1, position: [2.0, 4.675, 0.0], facing_deg: -90,
     size: [2.0, 0.65, 0.9], color: [0.36, 0.34, 0.32]}
  - {type: Cabinet, id: Cabinet_1, position: [1.3, 4.69, 0.0], facing_deg: -90, size: [0.6, 0.6, 0.86],
     color: [0.62, 0.45, 0.3], articulation: {joint: revolute, hinge: left}}
  - {type: Drawer, id: Drawer_1, position: [2.0, 4.69, 0.0], facing_deg: -90, size: [0.8, 0.6, 0.86],
     color: [0.62, 0.45, 0.3], articulation: {joint: prismatic, travel: 0.42, drawer_height: 0.16}}
  - {type: Cabinet, id: Cabinet_2, position: [2.7, 4.69, 0.0], facing_deg: -90, size: [0.6, 0.6, 0.86],
     color: [0.62, 0.45, 0.3], articulation: {joint: revolute, hinge: right}}
  - {type: CoffeeMachine, id: CoffeeMachine_1, position: [1.22, 4.8, 0.9], facing_deg: -90,
     size: [0.26, 0.32, 0.42], color: [0.16, 0.16, 0.18]}
  - {type: Microwave, id: Microwave_1, position: [2.62, 4.77, 0.9], facing_deg: -90,
     size: [0.55, 0.4, 0.32], color: [0.26, 0.26, 0.29],
     articulation: {joint: revolute, hinge: left, door_fraction: 0.72}}
  - {type: Sink, id: Sink_1, position: [3.4, 4.69, 0.0], facing_deg: -90, size: [0.8, 0.62, 0.9],
     color: [0.62, 0.45, 0.3]}
  - {type: SinkBasin, id: SinkBasin_1, position: [3.4, 4.64, 0.68], facing_deg: -90,
     size: [0.62, 0.38, 0.22], color: [0.75, 0.77, 0.8]}
  - {type: Faucet, id: Faucet_1, position: [3.4, 4.93, 0.9], facing_deg: -90, size: [0.05, 0.2, 0.28],
     color: [0.7, 0.72, 0.76]}
  - {type: CounterTop, id: CounterTop_2, position: [4.7, 4.675, 0.0], facing_deg: -90,
     size: [1.8, 0.65, 0.9], color: [0.36, 0.34, 0.32]}
  - {type: StoveBurner, id: StoveBurner_1, position: [4.12, 4.52, 0.9], size: [0.22, 0.22, 0.02]}
  - {type: StoveBurner, id: StoveBurner_2, position: [4.52, 4.52, 0.9], size: [0.22, 0.22, 0.02]}
  - {type: StoveBurner, id: StoveBurner_3, position: [4.12, 4.86, 0.9], size: [0.22, 0.22, 0.02]}
  - {type: StoveBurner, id: StoveBurner_4, position: [4.52, 4.86, 0.9], size: [0.22, 0.22, 0.02]}
  - {type: Cabinet, id: Cabinet_3, position: [4.1, 4.69, 0.0], facing_deg: -90, size: [0.6, 0.6, 0.86],
     color: [0.62, 0.45, 0.3], articulation: {joint: revolute, hinge: left}}
  - {type: Drawer, id: Drawer_2, position: [4.7, 4.69, 0.0], facing_deg: -90, size: [0.6, 0.6, 0.86],
     color: [0.62, 0.45, 0.3], articulation: {joint: prismatic, travel: 0.42, drawer_height: 0.16}}
  - {type: Cabinet, id: Cabinet_4, position: [5.3, 4.69, 0.0], facing_deg: -90, size: [0.6, 0.6, 0.86],
     color: [0.62, 0.45, 0.3], articulation: {joint: revolute, hinge: right}}
  # --- east wall, fronts facing west (-x) ---------------------------------------------------
  - {type: SideTable, id: SideTable_1, position: [5.72, 2.6, 0.0], facing_deg: 180, size: [0.7, 0.5, 0.62],
     color: [0.55, 0.38, 0.25]}
  - {type: DeskLamp, id: DeskLamp_1, position: [5.82, 2.82, 0.62], facing_deg: 180, size: [0.2, 0.2, 0.45],
     color: [0.2, 0.2, 0.22]}
  - {type: Shelf, id: Shelf_1, position: [5.8, 1.2, 0.0], facing_deg: 180, size: [0.9, 0.36, 1.3],
     color: [0.5, 0.35, 0.22], shelves: [0.45, 0.88]}
  # --- west wall, front facing east (+x) ----------------------------------------------------
  - {type: GarbageCan, id: GarbageCan_1, position: [0.3, 2.2, 0.0], facing_deg: 0, size: [0.36, 0.36, 0.5],
     color: [0.3, 0.32, 0.35]}
  # --- middle --------------------------------------------------------------------------------
  - {type: DiningTable, id: DiningTable_1, position: [2.6, 2.3, 0.0], facing_deg: -90, size: [1.6, 0.9, 0.76],
     color: [0.7, 0.5, 0.3]}

objects:
  - {type: Apple, id: Apple_1, candidates: [CounterTop_1, CounterTop_2, DiningTable_1]}
  - {type: Apple, id: Apple_2, candidates: [Fridge_1, DiningTable_1, CounterTop_1]}
  - {type: Bread, id: Bread_1, candidates: [CounterTop_1, DiningTable_1, CounterTop_2]}
  - {type: Potato, id: Potato_1, candidates: [CounterTop_2, DiningTable_1]}
  - {type: Potato, id: Potato_2, candidates: [Fridge_1, CounterTop_1, DiningTable_1]}
  - {type: Tomato, id: Tomato_1, candidates: [CounterTop_1, DiningTable_1, Fridge_1], weights: [2, 2, 1]}
  - {type: Lettuce, id: Lettuce_1, candidates: [CounterTop_2, DiningTable_1, Fridge_1], weights: [2, 2, 1]}
  - {type: Egg, id: Egg_1, candidates: [Fridge_1, CounterTop_1, DiningTable_1], weights: [1, 2, 2]}
  - {type: Mug, id: Mug_1, candidates: [CounterTop_1, DiningTable_1, CounterTop_2]}
  - {type: Mug, id: Mug_2, candidates: [Cabinet_1, Cabinet_2, DiningTable_1, Shelf_1], dirty: true}
  - {type: Cup, id: Cup_1, candidates: [CounterTop_2, DiningTable_1, Cabinet_2], weights: [3, 3, 1]}
  - {type: Bowl, id: Bowl_1, candidates: [CounterTop_1, DiningTable_1, Cabinet_3], weights: [2, 2, 1], dirty: true}
  - {type: Plate, id: Plate_1, candidates: [DiningTable_1, CounterTop_2, Cabinet_1], weights: [2, 2, 1], dirty: true}
  - {type: Pan, id: Pan_1, candidates: [StoveBurner, CounterTop_2], weights: [3, 1], dirty: true}
  - {type: Pot, id: Pot_1, candidates: [StoveBurner, Cabinet_3], weights: [3, 1]}
  - {type: Kettle, id: Kettle_1, candidates: [StoveBurner, CounterTop_2]}
  - {type: Knife, id: Knife_1, candidates: [CounterTop_1, DiningTable_1, CounterTop_2]}
  - {type: ButterKnife, id: ButterKnife_1, candidates: [DiningTable_1, CounterTop_1, Drawer_1], weights: [3, 3, 1]}
  - {type: Fork, id: Fork_1, candidates: [DiningTable_1, CounterTop_2]}
  - {type: Fork, id: Fork_2, candidates: [Drawer_2, CounterTop_1, DiningTable_1]}
  - {type: Spoon, id: Spoon_1, candidates: [DiningTable_1, CounterTop_2]}
  - {type: Spoon, id: Spoon_2, candidates: [Drawer_1, Drawer_2, CounterTop_1]}
  - {type: SaltShaker, id: SaltShaker_1, candidates: [CounterTop_1, DiningTable_1, Shelf_1]}
  - {type: SaltShaker, id: SaltShaker_2, candidates: [Cabinet_2, Shelf_1, CounterTop_2]}
  - {type: PepperShaker, id: PepperShaker_1, candidates: [CounterTop_2, Shelf_1, Cabinet_4], weights: [2, 2, 1]}
  - {type: DishSponge, id: DishSponge_1, candidates: [SinkBasin_1, CounterTop_1]}
  - {type: Book, id: Book_1, candidates: [SideTable_1, Shelf_1, DiningTable_1]}
  - {type: CellPhone, id: CellPhone_1, candidates: [SideTable_1, DiningTable_1, Drawer_2], weights: [2, 2, 1]}
  - {type: Spatula, id: Spatula_1, candidates: [CounterTop_2, CounterTop_1, Drawer_2], weights: [2, 2, 1]}
  - {type: Ladle, id: Ladle_1, candidates: [CounterTop_2, CounterTop_1, Drawer_1, Cabinet_4], weights: [3, 3, 1, 1]}
  - {type: WineBottle, id: WineBottle_1, candidates: [DiningTable_1, CounterTop_1, Fridge_1, Cabinet_4], weights: [3, 2, 1, 1]}
