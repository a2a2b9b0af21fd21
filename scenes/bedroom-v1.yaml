# bedroom-v1 — a one-room ALFRED-style bedroom (see scenes/_template.yaml for every field).
#
# Goal:          ALFRED's bedroom tasks (Pick, Pick Two, Examine under a lamp, Stack with a
#                bowl, a mug or a box).
# Objects:       the small things that lie around ALFRED's bedrooms (an alarm clock, books, CDs,
#                a phone, a credit card, keys, a laptop, pens and pencils, pillows, a mug, a bowl,
#                a baseball bat, a tennis racket, a box, a basketball, a remote, a vase, a watch).
# Randomisation: each object's receptacle is drawn from its candidates (the drawer and the safe
#                are closed), its spot and yaw; the agent's start pose.
# Success:       evaluated per task type by the world's goal checker (ALFRED's conditions).
#
# Layout (metres, x east, y north): a bed with its head on the north wall, a side table with a
# desk lamp beside it and a dresser further along; a desk with a desk lamp and a shelf on the
# east wall; a drawer, a safe and a garbage can on the south wall; an armchair in the south-west
# corner and a small dining table in the middle.

id: bedroom-v1
description: >-
  A bedroom with a bed, a side table, a dresser, a desk, a shelf, a drawer, a safe, an armchair,
  a small dining table, two desk lamps and a garbage can.

rules:
  - You can hold only one object at a time; put it down before picking up another.
  - Openable receptacles (drawers, the safe, boxes) must be open to put things in or take things out.
  - To look at an object under a lamp, hold the object and switch the lamp on.

room:
  width: 5.5
  depth: 5.0
  wall_height: 2.5
  floor_color: [0.66, 0.56, 0.44]
  wall_color: [0.86, 0.88, 0.9]

agent:
  radius: 0.2
  camera_height: 1.5
  reach: 1.5

randomisation:
  agent_start: {x: [3.3, 4.4], y: [1.4, 3.3], yaw_deg: [-180, 180]}
  object_yaw_deg: [-8, 8]
  dirty_probability: 0.0

furniture:
  # --- north wall, fronts facing south (-y) ---------------------------------------------------
  - {type: Bed, id: Bed_1, position: [1.3, 3.95, 0.0], facing_deg: -90, size: [1.6, 2.1, 1.1],
     color: [0.3, 0.42, 0.62]}
  - {type: SideTable, id: SideTable_1, position: [2.5, 4.695, 0.0], facing_deg: -90, size: [0.6, 0.5, 0.6],
     color: [0.5, 0.34, 0.22]}
  - {type: DeskLamp, id: DeskLamp_1, position: [2.66, 4.83, 0.6], facing_deg: -90, size: [0.2, 0.2, 0.45],
     color: [0.2, 0.2, 0.22]}
  - {type: Dresser, id: Dresser_1, position: [4.0, 4.74, 0.0], facing_deg: -90, size: [1.1, 0.5, 0.85],
     color: [0.62, 0.46, 0.3]}
  # --- east wall, fronts facing west (-x) -----------------------------------------------------
  - {type: Desk, id: Desk_1, position: [5.2, 2.6, 0.0], facing_deg: 180, size: [1.2, 0.6, 0.75],
     color: [0.55, 0.4, 0.27]}
  - {type: DeskLamp, id: DeskLamp_2, position: [5.35, 3.0, 0.75], facing_deg: 180, size: [0.2, 0.2, 0.45],
     color: [0.2, 0.2, 0.22]}
  - {type: Shelf, id: Shelf_1, position: [5.33, 1.0, 0.0], facing_deg: 180, size: [0.8, 0.32, 1.6],
     color: [0.5, 0.35, 0.22], shelves: [0.45, 0.9, 1.3]}
  # --- south wall, fronts facing north (+y) ---------------------------------------------------
  - {type: Drawer, id: Drawer_1, position: [2.3, 0.3, 0.0], facing_deg: 90, size: [0.6, 0.55, 0.75],
     color: [0.5, 0.36, 0.24], articulation: {joint: prismatic, travel: 0.38, drawer_height: 0.24}}
  - {type: Safe, id: Safe_1, position: [3.2, 0.3, 0.0], facing_deg: 90, size: [0.5, 0.5, 0.5],
     color: [0.2, 0.21, 0.23], articulation: {joint: revolute, hinge: left}}
  - {type: GarbageCan, id: GarbageCan_1, position: [4.2, 0.25, 0.0], facing_deg: 90, size: [0.35, 0.35, 0.45],
     color: [0.3, 0.32, 0.35]}
  # --- west side and middle -------------------------------------------------------------------
  - {type: ArmChair, id: ArmChair_1, position: [0.55, 1.2, 0.0], facing_deg: 0, size: [0.85, 0.85, 0.9],
     color: [0.4, 0.45, 0.3]}
  - {type: DiningTable, id: DiningTable_1, position: [2.6, 1.9, 0.0], facing_deg: 90, size: [1.2, 0.8, 0.76],
     color: [0.7, 0.5, 0.3]}

objects:
  - {type: Box, id: Box_1, candidates: [DiningTable_1, Desk_1]}
  - {type: Pillow, id: Pillow_1, candidates: [Bed_1, ArmChair_1]}
  - {type: Pillow, id: Pillow_2, candidates: [Bed_1]}
  - {type: BaseballBat, id: BaseballBat_1, candidates: [Bed_1, DiningTable_1]}
  - {type: TennisRacket, id: TennisRacket_1, candidates: [Bed_1, Desk_1, DiningTable_1]}
  - {type: Laptop, id: Laptop_1, candidates: [Desk_1, Bed_1]}
  - {type: BasketBall, id: BasketBall_1, candidates: [Bed_1, ArmChair_1]}
  - {type: Bowl, id: Bowl_1, candidates: [DiningTable_1, Desk_1, SideTable_1]}
  - {type: AlarmClock, id: AlarmClock_1, candidates: [SideTable_1, Desk_1, Dresser_1]}
  - {type: Book, id: Book_1, candidates: [Bed_1, SideTable_1, Shelf_1]}
  - {type: Book, id: Book_2, candidates: [Desk_1, Shelf_1, Bed_1]}
  - {type: CD, id: CD_1, candidates: [Desk_1, Shelf_1, Drawer_1]}
  - {type: CD, id: CD_2, candidates: [Dresser_1, GarbageCan_1, Desk_1]}
  - {type: CellPhone, id: CellPhone_1, candidates: [Bed_1, Dresser_1, SideTable_1]}
  - {type: CreditCard, id: CreditCard_1, candidates: [SideTable_1, Desk_1, Safe_1]}
  - {type: KeyChain, id: KeyChain_1, candidates: [Dresser_1, SideTable_1, Drawer_1]}
  - {type: Pen, id: Pen_1, candidates: [Desk_1, Drawer_1, SideTable_1]}
  - {type: Pencil, id: Pencil_1, candidates: [SideTable_1, Desk_1, GarbageCan_1]}
  - {type: Pencil, id: Pencil_2, candidates: [Desk_1, Dresser_1, Shelf_1]}
  - {type: Mug, id: Mug_1, candidates: [DiningTable_1, SideTable_1, Desk_1]}
  - {type: RemoteControl, id: RemoteControl_1, candidates: [Dresser_1, SideTable_1, ArmChair_1]}
  - {type: Vase, id: Vase_1, candidates: [Shelf_1, Dresser_1, Desk_1]}
  - {type: Watch, id: Watch_1, candidates: [Dresser_1, Safe_1, DiningTable_1, Shelf_1]}
