# ALFRED's object types and what can be done with each (DOMAIN.md §4-5; ALFRED's gen/constants.py
# and env/thor_env.py). The one table of these facts: the simulator's rules, the planner's grounder
# and the offline reasoner all read it (workbench.domain.alfred).
#
# A list is a folded string of type names. "X(Sliced)" stands for both X and XSliced. Names are
# ALFRED's type names exactly, including the "Glassbottle" spelling.

# The 108 ALFRED object types (gen/constants.py OBJECTS), without the sliced pieces.
objects: >-
  AlarmClock Apple ArmChair BaseballBat BasketBall Bathtub BathtubBasin Bed Blinds Book Boots Bowl
  Box Bread ButterKnife CD Cabinet Candle Cart CellPhone Chair Cloth CoffeeMachine CoffeeTable
  CounterTop CreditCard Cup Curtains Desk DeskLamp DiningTable DishSponge Drawer Dresser Egg
  FloorLamp Footstool Fork Fridge GarbageCan Glassbottle HandTowel HandTowelHolder HousePlant
  Kettle KeyChain Knife Ladle Laptop LaundryHamper LaundryHamperLid Lettuce LightSwitch Microwave
  Mirror Mug Newspaper Ottoman Painting Pan PaperTowel PaperTowelRoll Pen Pencil PepperShaker
  Pillow Plate Plunger Poster Pot Potato RemoteControl Safe SaltShaker ScrubBrush Shelf ShowerDoor
  ShowerGlass SideTable Sink SinkBasin SoapBar SoapBottle Sofa Spatula Spoon SprayBottle Statue
  StoveBurner StoveKnob TVStand TeddyBear Television TennisRacket TissueBox Toaster Toilet
  ToiletPaper ToiletPaperHanger ToiletPaperRoll Tomato Towel TowelHolder Vase Watch WateringCan
  Window WineBottle

# AI2-THOR types outside that list that the expert still acts on (ToggleOn Faucet).
thor_extra: >-
  Faucet

# Sliceable type -> the type of its pieces (constants also list Egg; no egg is ever sliced).
sliced:
  Apple: AppleSliced
  Bread: BreadSliced
  Lettuce: LettuceSliced
  Potato: PotatoSliced
  Tomato: TomatoSliced

# The 58 types the ALFRED expert actually picks up.
pickupable: >-
  AlarmClock Apple(Sliced) BaseballBat BasketBall Book Bowl Box Bread(Sliced) ButterKnife CD
  Candle CellPhone Cloth CreditCard Cup DishSponge Egg Fork Glassbottle HandTowel Kettle KeyChain
  Knife Ladle Laptop Lettuce(Sliced) Mug Newspaper Pan Pen Pencil PepperShaker Pillow Plate
  Plunger Pot Potato(Sliced) RemoteControl SaltShaker SoapBar SoapBottle Spatula Spoon SprayBottle
  Statue TennisRacket TissueBox ToiletPaper Tomato(Sliced) Vase Watch WateringCan WineBottle

# Receptacles that can themselves be picked up; their contents move with them.
movable_receptacles: >-
  Bowl Box Cup Mug Plate Pan Pot

# OPENABLE_CLASS_LIST, plus Laptop (opened and closed; forced closed when picked up).
openable: >-
  Fridge Cabinet Microwave Drawer Safe Box Laptop

# Lamps (Examine targets) and the appliances the expert switches (microwave, faucet, coffee machine).
toggleable: >-
  DeskLamp FloorLamp Microwave Faucet CoffeeMachine

# Lamps, in order of preference when an instruction just says "lamp".
lamps: >-
  DeskLamp FloorLamp

# Slicing needs one of these in hand (ALFRED: a held type whose name contains "Knife").
knives: >-
  Knife ButterKnife

# The state-change tasks: the state each leaves its object in, the receptacle the object goes in,
# the appliance that is switched (or closed) to change it, and what it applies to.
state_changes:
  Heat:
    state: hot
    receptacle: Microwave
    switch: Microwave
    applies_to: >-
      Apple(Sliced) Bread(Sliced) Cup Egg Mug Plate Potato(Sliced) Tomato(Sliced)
  Cool:
    state: cold
    receptacle: Fridge
    switch: Fridge
    applies_to: >-
      Apple(Sliced) Bowl Bread(Sliced) Cup Egg Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced)
      Tomato(Sliced) WineBottle
  Clean:
    state: clean
    receptacle: SinkBasin
    switch: Faucet
    applies_to: >-
      Apple(Sliced) Bowl ButterKnife Cloth Cup DishSponge Egg Fork Kettle Knife Ladle
      Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced) SoapBar Spatula Spoon Tomato(Sliced)

# VAL_RECEPTACLE_OBJECTS: receptacle type -> the object types it accepts.
accepts:
  CounterTop: >-
    AlarmClock Apple(Sliced) BaseballBat BasketBall Book Bowl Box Bread(Sliced) ButterKnife CD
    Candle CellPhone Cloth CreditCard Cup DishSponge Egg Fork Glassbottle HandTowel Kettle
    KeyChain Knife Ladle Laptop Lettuce(Sliced) Mug Newspaper Pan PaperTowel Pen Pencil
    PepperShaker Plate Pot Potato(Sliced) RemoteControl SaltShaker SoapBar SoapBottle Spatula
    Spoon SprayBottle Statue TennisRacket TissueBox ToiletPaper ToiletPaperRoll Tomato(Sliced)
    Vase Watch WateringCan WineBottle
  DiningTable: >-
    AlarmClock Apple(Sliced) BaseballBat BasketBall Book Bowl Box Bread(Sliced) ButterKnife CD
    Candle CellPhone Cloth CreditCard Cup DishSponge Egg Fork Glassbottle HandTowel Kettle
    KeyChain Knife Ladle Laptop Lettuce(Sliced) Mug Newspaper Pan PaperTowel Pen Pencil
    PepperShaker Plate Pot Potato(Sliced) RemoteControl SaltShaker SoapBar SoapBottle Spatula
    Spoon SprayBottle Statue TennisRacket TissueBox ToiletPaper ToiletPaperRoll Tomato(Sliced)
    Vase Watch WateringCan WineBottle
  CoffeeTable: >-
    AlarmClock Apple(Sliced) BaseballBat BasketBall Book Bowl Box Bread(Sliced) ButterKnife CD
    Candle CellPhone Cloth CreditCard Cup DishSponge Egg Fork Glassbottle HandTowel Kettle
    KeyChain Knife Ladle Laptop Lettuce(Sliced) Mug Newspaper Pan PaperTowel Pen Pencil
    PepperShaker Plate Pot Potato(Sliced) RemoteControl SaltShaker SoapBar SoapBottle Spatula
    Spoon SprayBottle Statue TennisRacket TissueBox ToiletPaper ToiletPaperRoll Tomato(Sliced)
    Vase Watch WateringCan WineBottle
  SideTable: >-
    AlarmClock Apple(Sliced) BaseballBat BasketBall Book Bowl Box Bread(Sliced) ButterKnife CD
    Candle CellPhone Cloth CreditCard Cup DishSponge Egg Fork Glassbottle HandTowel Kettle
    KeyChain Knife Ladle Laptop Lettuce(Sliced) Mug Newspaper Pan PaperTowel Pen Pencil
    PepperShaker Plate Pot Potato(Sliced) RemoteControl SaltShaker SoapBar SoapBottle Spatula
    Spoon SprayBottle Statue TennisRacket TissueBox ToiletPaper ToiletPaperRoll Tomato(Sliced)
    Vase Watch WateringCan WineBottle
  Shelf: >-
    AlarmClock Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup DishSponge Glassbottle
    HandTowel Kettle KeyChain Mug Newspaper PaperTowel Pen Pencil PepperShaker Plate Pot
    RemoteControl SaltShaker SoapBar SoapBottle SprayBottle Statue TissueBox ToiletPaper
    ToiletPaperRoll Vase Watch WateringCan WineBottle
  Desk: >-
    AlarmClock BasketBall Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup Glassbottle
    KeyChain Laptop Mug Newspaper Pen Pencil Plate RemoteControl SoapBottle SprayBottle Statue
    TennisRacket TissueBox ToiletPaper ToiletPaperRoll Vase Watch WateringCan WineBottle
  Dresser: >-
    AlarmClock BasketBall Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup Glassbottle
    KeyChain Laptop Mug Newspaper Pen Pencil Plate RemoteControl SprayBottle Statue TennisRacket
    TissueBox ToiletPaper ToiletPaperRoll Vase Watch WateringCan WineBottle
  Cabinet: >-
    Book Bowl Box CD Candle Cloth Cup DishSponge Glassbottle HandTowel Kettle Ladle Mug Newspaper
    Pan PepperShaker Plate Plunger Pot SaltShaker SoapBar SoapBottle SprayBottle TissueBox
    ToiletPaper ToiletPaperRoll Vase WateringCan WineBottle
  Drawer: >-
    Book ButterKnife CD Candle CellPhone Cloth CreditCard DishSponge Fork HandTowel KeyChain Knife
    Ladle Newspaper Pen Pencil PepperShaker RemoteControl SaltShaker SoapBar SoapBottle Spatula
    Spoon SprayBottle TissueBox ToiletPaper ToiletPaperRoll Watch WateringCan
  SinkBasin: >-
    Apple(Sliced) Bowl ButterKnife Cloth Cup DishSponge Egg Fork Glassbottle HandTowel Kettle
    Knife Ladle Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced) SoapBar Spatula Spoon
    Tomato(Sliced)
  BathtubBasin: >-
    Cloth DishSponge HandTowel SoapBar
  GarbageCan: >-
    Apple(Sliced) Bread(Sliced) CD Cloth DishSponge Egg HandTowel Lettuce(Sliced) Newspaper
    PaperTowel Pen Pencil Potato(Sliced) SoapBar SoapBottle SprayBottle TissueBox ToiletPaper
    ToiletPaperRoll Tomato(Sliced) WineBottle
  Fridge: >-
    Apple(Sliced) Bowl Bread(Sliced) Cup Egg Glassbottle Lettuce(Sliced) Mug Pan Plate Pot
    Potato(Sliced) Tomato(Sliced) WineBottle
  Microwave: >-
    Apple(Sliced) Bowl Bread(Sliced) Cup Egg Glassbottle Mug Plate Potato(Sliced) Tomato(Sliced)
  Box: >-
    AlarmClock Book CD Candle CellPhone Cloth CreditCard DishSponge Glassbottle KeyChain Mug
    PaperTowel Pen Pencil RemoteControl Statue TissueBox Vase Watch
  Bowl: >-
    Apple(Sliced) ButterKnife CD Candle CellPhone Cloth CreditCard DishSponge Egg Fork KeyChain
    Knife Ladle Lettuce(Sliced) Mug PaperTowel Pen Pencil Potato(Sliced) RemoteControl Spatula
    Spoon Tomato(Sliced) Watch
  Plate: >-
    AlarmClock Apple(Sliced) Book ButterKnife CD Candle CellPhone Cloth CreditCard DishSponge Egg
    Fork Glassbottle KeyChain Knife Ladle Lettuce(Sliced) Mug PaperTowel Pen Pencil Potato(Sliced)
    Spatula Spoon TissueBox Tomato(Sliced) Watch
  Pan: >-
    Apple(Sliced) ButterKnife DishSponge Egg Fork Knife Ladle Lettuce(Sliced) Potato(Sliced)
    Spatula Spoon Tomato(Sliced)
  Pot: >-
    Apple(Sliced) ButterKnife DishSponge Egg Fork Knife Ladle Lettuce(Sliced) Potato(Sliced)
    Spatula Spoon Tomato(Sliced)
  Mug: >-
    ButterKnife Fork KeyChain Knife Pen Pencil Spoon Watch
  Cup: >-
    ButterKnife Fork Spoon
  ArmChair: >-
    BasketBall Book Box CellPhone Cloth CreditCard KeyChain Laptop Newspaper Pillow RemoteControl
  Sofa: >-
    BasketBall Book Box CellPhone Cloth CreditCard KeyChain Laptop Newspaper Pillow RemoteControl
  Ottoman: >-
    BasketBall Book Box CellPhone Cloth CreditCard KeyChain Laptop Newspaper Pillow RemoteControl
  Bed: >-
    BaseballBat BasketBall Book CellPhone Laptop Newspaper Pillow TennisRacket
  Toilet: >-
    Candle Cloth DishSponge HandTowel Newspaper PaperTowel SoapBar SoapBottle SprayBottle
    TissueBox ToiletPaper ToiletPaperRoll
  Cart: >-
    Candle Cloth DishSponge HandTowel Mug PaperTowel Plunger SoapBar SoapBottle SprayBottle Statue
    TissueBox ToiletPaper ToiletPaperRoll Vase
  Safe: >-
    CD CellPhone CreditCard KeyChain Statue Vase Watch
  CoffeeMachine: >-
    Mug
  StoveBurner: >-
    Kettle Pan Pot
  Toaster: >-
    BreadSliced
  ToiletPaperHanger: >-
    ToiletPaper ToiletPaperRoll
  HandTowelHolder: >-
    HandTowel
  TowelHolder: >-
    Towel
  LaundryHamper: >-
    Cloth
  TVStand: >-
    TissueBox
