# bathroom-v1 — a one-room ALFRED-style bathroom (see scenes/_template.yaml for every field).
#
# Goal:          ALFRED's bathroom tasks (Pick, Pick Two, Clean in the sink, Stack).
# Objects:       the small things that lie around ALFRED's bathrooms (candles, cloths, a hand
#                towel, a towel, a plunger, soap bars, a soap bottle, spray bottles, toilet paper,
#                a tissue box, a dish sponge).
# Randomisation: each object's receptacle is drawn from its candidates (the cabinet and the
#                drawer are closed), its spot and yaw; the agent's start pose.
# Success:       evaluated per task type by the world's goal checker (ALFRED's conditions).
#
# Layout (metres, x east, y north): a bathtub, a toilet with a paper hanger and a cart on the
# south wall; a vanity on the north wall (counter over a cabinet and a drawer, a sink with its
# faucet) with a hand towel holder beside it; a shelf and a garbage can on the east wall; a side
# table, a dresser and a towel holder on the west wall.

id: bathroom-v1
description: >-
  A bathroom with a bathtub, a toilet, a sink with a faucet, a counter over a cabinet and a
  drawer, a cart, a shelf, a side table, a dresser, towel holders, a toilet paper hanger and a garbage can.

rules:
  - You can hold only one object at a time; put it down before picking up another.
  - An object in the sink basin gets clean when the faucet is switched on.
  - Openable receptacles (the cabinet, the drawer) must be open to put things in or take things out.

room:
  width: 4.6
  depth: 4.0
  wall_height: 2.4
  floor_color: [0.8, 0.8, 0.78]
  wall_color: [0.78, 0.84, 0.86]

agent:
  radius: 0.2
  camera_height: 1.5
  reach: 1.5

randomisation:
  agent_start: {x: [1.6, 3.2], y: [1.5, 2.4], yaw_deg: [-180, 180]}
  object_yaw_deg: [-15, 15]
  dirty_probability: 0.3

furniture:
  # --- south wall, fronts facing north (+y) ---------------------------------------------------
  - {type: Bathtub, id: Bathtub_1, position: [1.05, 0.39, 0.0], facing_deg: 90, size: [1.7, 0.75, 0.56],
     color: [0.95, 0.95, 0.94]}
  - {type: BathtubBasin, id: BathtubBasin_1, position: [1.05, 0.405, 0.14], facing_deg: 90,
     size: [1.5, 0.58, 0.42], color: [0.95, 0.95, 0.94]}
  - {type: Toilet, id: Toilet_1, position: [2.45, 0.36, 0.0], facing_deg: 90, size: [0.4, 0.7, 0.78],
     color: [0.95, 0.95, 0.94]}
  - {type: ToiletPaperHanger, id: ToiletPaperHanger_1, position: [2.9, 0.055, 0.7], facing_deg: 90,
     size: [0.16, 0.11, 0.09], color: [0.75, 0.76, 0.8]}
  - {type: Cart, id: Cart_1, position: [3.9, 0.3, 0.0], facing_deg: 90, size: [0.6, 0.42, 0.9],
     color: [0.9, 0.9, 0.9]}
  # --- north wall, fronts facing south (-y) ---------------------------------------------------
  - {type: CounterTop, id: CounterTop_1, position: [1.2, 3.675, 0.0], facing_deg: -90,
     size: [1.4, 0.65, 0.88], color: [0.85, 0.84, 0.8]}
  - {type: Cabinet, id: Cabinet_1, position: [0.8, 3.69, 0.0], facing_deg: -90, size: [0.6, 0.6, 0.84],
     color: [0.55, 0.42, 0.3], articulation: {joint: revolute, hinge: left}}
  - {type: Drawer, id: Drawer_1, position: [1.5, 3.69, 0.0], facing_deg: -90, size: [0.6, 0.6, 0.84],
     color: [0.55, 0.42, 0.3], articulation: {joint: prismatic, travel: 0.4, drawer_height: 0.3}}
  - {type: Sink, id: Sink_1, position: [2.3, 3.69, 0.0], facing_deg: -90, size: [0.8, 0.62, 0.88],
     color: [0.55, 0.42, 0.3]}
  - {type: SinkBasin, id: SinkBasin_1, position: [2.3, 3.64, 0.66], facing_deg: -90,
     size: [0.62, 0.38, 0.22], color: [0.92, 0.93, 0.95]}
  - {type: Faucet, id: Faucet_1, position: [2.3, 3.93, 0.88], facing_deg: -90, size: [0.05, 0.2, 0.28],
     color: [0.7, 0.72, 0.76]}
  - {type: HandTowelHolder, id: HandTowelHolder_1, position: [3.2, 3.955, 0.95], facing_deg: -90,
     size: [0.35, 0.09, 0.08], color: [0.75, 0.76, 0.8]}
  # --- east wall, fronts facing west (-x) -----------------------------------------------------
  - {type: Shelf, id: Shelf_1, position: [4.44, 2.0, 0.0], facing_deg: 180, size: [0.8, 0.32, 1.4],
     color: [0.9, 0.9, 0.88], shelves: [0.45, 0.9]}
  - {type: GarbageCan, id: GarbageCan_1, position: [4.35, 3.4, 0.0], facing_deg: 180, size: [0.32, 0.32, 0.4],
     color: [0.3, 0.32, 0.35]}
  # --- west wall, fronts facing east (+x) -----------------------------------------------------
  - {type: SideTable, id: SideTable_1, position: [0.3, 2.3, 0.0], facing_deg: 0, size: [0.5, 0.5, 0.6],
     color: [0.55, 0.42, 0.3]}
  - {type: Dresser, id: Dresser_1, position: [0.25, 3.0, 0.0], facing_deg: 0, size: [0.6, 0.45, 0.8],
     color: [0.6, 0.47, 0.34]}
  - {type: TowelHolder, id: TowelHolder_1, position: [0.05, 1.4, 1.1], facing_deg: 0, size: [0.6, 0.1, 0.08],
     color: [0.75, 0.76, 0.8]}

objects:
  - {type: Towel, id: Towel_1, candidates: [TowelHolder_1]}
  - {type: HandTowel, id: HandTowel_1, candidates: [HandTowelHolder_1]}
  - {type: Plunger, id: Plunger_1, candidates: [Cart_1, Cabinet_1]}
  - {type: SoapBar, id: SoapBar_1, candidates: [SinkBasin_1, CounterTop_1, Shelf_1], dirty: true}
  - {type: SoapBar, id: SoapBar_2, candidates: [CounterTop_1, GarbageCan_1, Cabinet_1, BathtubBasin_1]}
  - {type: SoapBottle, id: SoapBottle_1, candidates: [CounterTop_1, Cabinet_1, Shelf_1]}
  - {type: SprayBottle, id: SprayBottle_1, candidates: [CounterTop_1, Shelf_1, Toilet_1]}
  - {type: SprayBottle, id: SprayBottle_2, candidates: [Cabinet_1, SideTable_1, Cart_1]}
  - {type: Cloth, id: Cloth_1, candidates: [Cabinet_1, BathtubBasin_1, CounterTop_1], dirty: true}
  - {type: Cloth, id: Cloth_2, candidates: [Shelf_1, Cart_1, SideTable_1]}
  - {type: ToiletPaper, id: ToiletPaper_1, candidates: [ToiletPaperHanger_1]}
  - {type: ToiletPaper, id: ToiletPaper_2, candidates: [Toilet_1, Cart_1, Cabinet_1]}
  - {type: Candle, id: Candle_1, candidates: [Toilet_1, CounterTop_1, Shelf_1]}
  - {type: Candle, id: Candle_2, candidates: [SideTable_1, Cart_1, Shelf_1, Dresser_1]}
  - {type: TissueBox, id: TissueBox_1, candidates: [CounterTop_1, Toilet_1, SideTable_1, Dresser_1]}
  - {type: DishSponge, id: DishSponge_1, candidates: [BathtubBasin_1, Cart_1, SinkBasin_1], dirty: true}
