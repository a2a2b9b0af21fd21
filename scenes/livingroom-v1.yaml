# livingroom-v1 — a one-room ALFRED-style living room (see scenes/_template.yaml for every field).
#
# Goal:          ALFRED's living-room tasks (Pick, Pick Two, Examine under a lamp, Stack with a
#                box or a plate).
# Objects:       the small things that lie around ALFRED's living rooms (remotes, keys, credit
#                cards, a laptop, pillows, a box, statues, vases, a watch, a newspaper, a
#                watering can, books, a plate, a phone, a tissue box, pencils, a bowl, a candle).
# Randomisation: each object's receptacle is drawn from its candidates (the drawer is closed),
#                its spot and yaw; the agent's start pose.
# Success:       evaluated per task type by the world's goal checker (ALFRED's conditions).
#
# Layout (metres, x east, y north): a sofa on the south wall facing a coffee table, a side table
# with a desk lamp beside it and a floor lamp in the south-west corner, an armchair and an
# ottoman on the west side, a TV stand with a television, a chest of drawers and a garbage can on
# the north wall, a desk and a dining table in the north half, a dresser and a shelf on the east
# wall.

id: livingroom-v1
description: >-
  A living room with a sofa, an armchair, an ottoman, a coffee table, a side table, a TV stand,
  a dresser, a shelf, a desk, a dining table, a drawer, a floor lamp and a desk lamp.

rules:
  - You can hold only one object at a time; put it down before picking up another.
  - Openable receptacles (drawers, boxes) must be open to put things in or take things out.
  - To look at an object under a lamp, hold the object and switch the lamp on.

room:
  width: 6.5
  depth: 5.5
  wall_height: 2.5
  floor_color: [0.62, 0.5, 0.38]
  wall_color: [0.88, 0.86, 0.8]

agent:
  radius: 0.2
  camera_height: 1.5
  reach: 1.5

randomisation:
  agent_start: {x: [2.0, 4.4], y: [2.7, 3.3], yaw_deg: [-180, 180]}
  object_yaw_deg: [-8, 8]
  dirty_probability: 0.0

furniture:
  # --- south wall, fronts facing north (+y) -------------------------------------------------
  - {type: Sofa, id: Sofa_1, position: [3.0, 0.5, 0.0], facing_deg: 90, size: [2.1, 0.9, 0.85],
     color: [0.35, 0.4, 0.5]}
  - {type: SideTable, id: SideTable_1, position: [4.5, 0.35, 0.0], facing_deg: 90, size: [0.5, 0.5, 0.6],
     color: [0.5, 0.34, 0.22]}
  - {type: DeskLamp, id: DeskLamp_1, position: [4.6, 0.28, 0.6], facing_deg: 90, size: [0.2, 0.2, 0.45],
     color: [0.2, 0.2, 0.22]}
  - {type: FloorLamp, id: FloorLamp_1, position: [0.35, 0.35, 0.0], facing_deg: 45, size: [0.32, 0.32, 1.6],
     color: [0.15, 0.15, 0.16]}
  # --- middle ---------------------------------------------------------------------------------
  - {type: CoffeeTable, id: CoffeeTable_1, position: [3.0, 2.0, 0.0], facing_deg: 90, size: [1.3, 0.7, 0.45],
     color: [0.45, 0.3, 0.2]}
  # --- west side, facing east (+x) ----------------------------------------------------------
  - {type: ArmChair, id: ArmChair_1, position: [0.6, 1.75, 0.0], facing_deg: 0, size: [0.85, 0.85, 0.9],
     color: [0.58, 0.28, 0.22]}
  - {type: Ottoman, id: Ottoman_1, position: [1.55, 2.9, 0.0], facing_deg: 0, size: [0.6, 0.55, 0.42],
     color: [0.55, 0.33, 0.22]}
  - {type: Desk, id: Desk_1, position: [0.4, 3.9, 0.0], facing_deg: 0, size: [1.1, 0.6, 0.75],
     color: [0.55, 0.4, 0.27]}
  # --- north wall, fronts facing south (-y) ---------------------------------------------------
  - {type: TVStand, id: TVStand_1, position: [3.0, 5.27, 0.0], facing_deg: -90, size: [1.4, 0.45, 0.5],
     color: [0.3, 0.22, 0.16]}
  - {type: Television, id: Television_1, position: [3.0, 5.37, 0.5], facing_deg: -90, size: [1.0, 0.22, 0.65],
     color: [0.05, 0.05, 0.06]}
  - {type: Drawer, id: Drawer_1, position: [4.45, 5.2, 0.0], facing_deg: -90, size: [0.6, 0.55, 0.75],
     color: [0.5, 0.36, 0.24], articulation: {joint: prismatic, travel: 0.38, drawer_height: 0.24}}
  - {type: GarbageCan, id: GarbageCan_1, position: [5.3, 5.25, 0.0], facing_deg: -90, size: [0.35, 0.35, 0.45],
     color: [0.3, 0.32, 0.35]}
  - {type: DiningTable, id: DiningTable_1, position: [1.9, 4.55, 0.0], facing_deg: -90, size: [1.2, 0.8, 0.76],
     color: [0.7, 0.5, 0.3]}
  # --- east wall, fronts facing west (-x) ---------------------------------------------------
  - {type: Dresser, id: Dresser_1, position: [6.22, 3.5, 0.0], facing_deg: 180, size: [1.1, 0.5, 0.85],
     color: [0.62, 0.46, 0.3]}
  - {type: Shelf, id: Shelf_1, position: [6.3, 1.6, 0.0], facing_deg: 180, size: [0.9, 0.36, 1.6],
     color: [0.5, 0.35, 0.22], shelves: [0.45, 0.9, 1.3]}

objects:
  - {type: Box, id: Box_1, candidates: [DiningTable_1, Sofa_1, CoffeeTable_1]}
  - {type: Laptop, id: Laptop_1, candidates: [Desk_1, ArmChair_1, DiningTable_1]}
  - {type: Pillow, id: Pillow_1, candidates: [Sofa_1, ArmChair_1]}
  - {type: Pillow, id: Pillow_2, candidates: [Sofa_1, Ottoman_1, ArmChair_1]}
  - {type: Newspaper, id: Newspaper_1, candidates: [Dresser_1, Sofa_1, CoffeeTable_1, Ottoman_1]}
  - {type: WateringCan, id: WateringCan_1, candidates: [DiningTable_1, Shelf_1, Desk_1]}
  - {type: Plate, id: Plate_1, candidates: [DiningTable_1, Shelf_1]}
  - {type: Bowl, id: Bowl_1, candidates: [DiningTable_1, Shelf_1]}
  - {type: RemoteControl, id: RemoteControl_1, candidates: [CoffeeTable_1, Sofa_1, ArmChair_1], weights: [3, 2, 1]}
  - {type: RemoteControl, id: RemoteControl_2, candidates: [SideTable_1, Sofa_1, Dresser_1]}
  - {type: KeyChain, id: KeyChain_1, candidates: [CoffeeTable_1, DiningTable_1, Drawer_1, Sofa_1]}
  - {type: KeyChain, id: KeyChain_2, candidates: [SideTable_1, ArmChair_1, Dresser_1, Shelf_1]}
  - {type: CreditCard, id: CreditCard_1, candidates: [CoffeeTable_1, DiningTable_1, Sofa_1]}
  - {type: CreditCard, id: CreditCard_2, candidates: [Desk_1, Drawer_1, SideTable_1]}
  - {type: Statue, id: Statue_1, candidates: [Shelf_1, Dresser_1, SideTable_1]}
  - {type: Statue, id: Statue_2, candidates: [DiningTable_1, Shelf_1]}
  - {type: Vase, id: Vase_1, candidates: [Shelf_1, Dresser_1, DiningTable_1]}
  - {type: Vase, id: Vase_2, candidates: [Shelf_1, Desk_1]}
  - {type: Watch, id: Watch_1, candidates: [DiningTable_1, Dresser_1]}
  - {type: Book, id: Book_1, candidates: [SideTable_1, Shelf_1, Desk_1]}
  - {type: CellPhone, id: CellPhone_1, candidates: [Desk_1, SideTable_1, Sofa_1, Dresser_1]}
  - {type: TissueBox, id: TissueBox_1, candidates: [SideTable_1, TVStand_1]}
  - {type: Pencil, id: Pencil_1, candidates: [Desk_1, Drawer_1, DiningTable_1]}
  - {type: Candle, id: Candle_1, candidates: [DiningTable_1, Shelf_1, Dresser_1]}
