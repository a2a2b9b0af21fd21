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

# Types AI2-THOR also lets an agent pick up, though the expert never does in the data.
also_pickupable: >-
  Boots PaperTowel PaperTowelRoll ScrubBrush TeddyBear ToiletPaperRoll Towel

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

# Open surfaces to set things down on, in order of preference.
surfaces: >-
  CounterTop DiningTable SideTable CoffeeTable Desk Shelf Dresser TVStand Cart Ottoman Bed Sofa
  ArmChair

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

# Natural names: the phrases people use for each type (lower case, singular), with the candidate
# types they name, preferred first (a phrase names the first candidate the scene has). A later
# entry for the same phrase replaces an earlier one. Everyday English, never one instruction's
# wording.
names:
  - AlarmClock: alarm clock, alarm, clock, alarmclock
  - Apple: apple, fruit
  - BaseballBat: baseball bat, bat, baseball
  - BasketBall: basketball, basket ball, ball
  - Book: book, textbook, novel, notebook, journal, diary, paperback, hardcover
  - Bowl: bowl, dish bowl, glass bowl
  - Bowl Box Pot Cup: container
  - Box: box, cardboard box, carton, package
  - Bread: bread, loaf, loaf of bread, bun, roll of bread, baguette
  - ButterKnife: butter knife, butterknife, table knife, dinner knife
  - CD: cd, disc, disk, dvd, compact disc, cds
  - Candle: candle, candlestick
  - CellPhone: cell phone, cellphone, phone, mobile phone, smartphone, mobile, smart phone, iphone
  - Cloth: cloth, rag, washcloth, wash cloth, dish cloth, dishcloth, washrag, facecloth, face cloth
  - CreditCard: credit card, card, bank card, debit card, creditcard
  - Cup Mug: cup
  - Cup: glass, wine glass, martini glass, drinking glass, glass cup, wine cup, tumbler, goblet
  - DishSponge: sponge, dish sponge, dishsponge, scrubber, scouring pad, scourer
  - Egg: egg
  - Fork: fork
  - Glassbottle: glass bottle, glassbottle, water bottle
  - HandTowel Towel Cloth: towel, hand towel, handtowel
  - Kettle: kettle, tea kettle, teakettle, teapot, tea pot
  - KeyChain: key chain, keychain, key, keys, set of keys, key ring, keyring
  - Knife ButterKnife: knife, kitchen knife, bread knife, large knife, sharp knife, cleaver
  - Ladle: ladle, laddle, soup ladle, scoop, ice cream scoop, serving spoon
  - Laptop: laptop, lap top, computer, notebook computer, laptop computer
  - Lettuce: lettuce, cabbage, head of lettuce, lettuce head, salad, green vegetable, leafy vegetable, leafy green, romaine
  - Mug: mug, coffee mug, coffee cup, tea cup, teacup
  - Newspaper: newspaper, paper, news paper, newsletter, magazine
  - Pan: pan, frying pan, skillet, sauce pan, saucepan, fry pan, wok, griddle
  - PaperTowel PaperTowelRoll: paper towel, paper towels, roll of paper towels
  - Pen: pen, ballpoint, marker, highlighter
  - Pencil: pencil
  - PepperShaker: pepper shaker, pepper, peppershaker, pepper grinder
  - Pillow: pillow, cushion, throw pillow
  - Plate: plate, dish, saucer, tray, platter
  - Plunger: plunger
  - Pot: pot, cooking pot, stock pot, stockpot, saucepot, dutch oven, casserole
  - Potato: potato, spud
  - RemoteControl: remote control, remote, controller, tv remote, remotecontrol, clicker
  - SaltShaker: salt shaker, salt, saltshaker
  - SaltShaker PepperShaker: shaker
  - ScrubBrush: scrub brush, brush, toilet brush
  - SoapBar: soap, bar of soap, soap bar, soapbar, bar
  - SoapBottle: soap bottle, soap dispenser, dispenser, lotion, bottle of lotion, pump bottle, hand soap, bottle of soap, liquid soap, shampoo, soapbottle, dish soap, soap container, body wash, hand wash, soap pump
  - Spatula: spatula, turner, flipper
  - Spoon: spoon, teaspoon, tablespoon
  - SprayBottle: spray bottle, spray, cleaner, spraybottle, bottle of cleaner, bottle of cleaning spray, cleaning spray, spray can, cleaning supply
  - SprayBottle SoapBottle WineBottle Glassbottle: bottle
  - Statue: statue, figurine, sculpture, statuette, figure
  - TeddyBear: teddy bear, teddy, stuffed animal, bear
  - TennisRacket: tennis racket, tennis racquet, racket, racquet
  - TissueBox: tissue box, tissues, box of tissues, box of tissue, tissue, kleenex
  - ToiletPaper ToiletPaperRoll: toilet paper, roll of toilet paper, toilet paper roll, tp, toilet roll, toiletpaper, loo roll, toilet tissue
  - Tomato: tomato
  - Vase: vase, jar, urn
  - Watch: watch, wristwatch, wrist watch
  - WateringCan: watering can, watering pot, wateringcan
  - WineBottle: wine bottle, bottle of wine, wine, winebottle
  - Boots: boots, boot
  # furniture and places
  - ArmChair Chair Sofa: chair, armchair, arm chair, recliner, sofa chair
  - BathtubBasin Bathtub: bathtub, bath tub, tub, bath, bathtub basin
  - Bed: bed, mattress
  - Cabinet: cabinet, cupboard, cabinets, pantry, kitchen cabinet
  - Cart: cart, rack, metal rack, trolley, metal shelf, metal cart
  - CoffeeMachine: coffee maker, coffee machine, coffeemaker, coffeemachine, espresso machine, coffee pot maker
  - CoffeeTable DiningTable SideTable: coffee table, center table, living room table, centre table
  - CounterTop: counter, countertop, counter top, kitchen counter, island, kitchen island, worktop, bar counter, counters, vanity, bathroom vanity
  - Desk: desk, writing desk, computer desk, study table, writing table
  - DiningTable SideTable CoffeeTable Desk: table, dining table, kitchen table, round table, dinner table, dining room table, diningtable
  - Drawer: drawer, drawers
  - Dresser Desk: dresser, bureau, chest of drawers, tv stand, television stand, tv table, tvstand, chest
  - Fridge: fridge, refrigerator, freezer, icebox
  - GarbageCan: garbage can, garbage, trash, trash can, trashcan, bin, trash bin, garbage bin, recycling bin, recycle bin, waste basket, wastebasket, waste bin, dustbin, rubbish bin, wastepaper basket, basket
  - HandTowelHolder TowelHolder: towel holder, towel rack, towel ring, towel bar
  - LaundryHamper: laundry hamper, hamper, laundry basket
  - Microwave: microwave, microwave oven, oven, microwaves
  - Ottoman Sofa: ottoman, footstool, foot stool, stool, sofa stool, foot rest, footrest, pouf, bench
  - Safe: safe, lockbox, strongbox
  - Shelf: shelf, shelves, shelving, bookshelf, book shelf, shelf rack, entertainment center, bookcase, ledge
  - SideTable DiningTable: side table, end table, night stand, nightstand, bedside table, night table, bedside, corner table, small table, endtable, sidetable, stand
  - SinkBasin Sink: sink, sink basin, basin, kitchen sink, bathroom sink, sinkbasin, sinks
  - Sofa: sofa, couch, couch cushion, sofa cushion, sofa seat, couch seat, loveseat, love seat, settee, divan, futon
  - StoveBurner: stove, burner, stove burner, stovetop, stove top, range, hob, cooktop, stoveburner, cooker, gas, gas stove, gas cooker
  - Toaster: toaster
  - Toilet: toilet, toilet tank, water tank, tank, flusher, commode, toilet lid, toilet seat
  - ToiletPaperHanger: toilet paper holder, toilet paper hanger, toilet paper dispenser, paper holder, holder, roll holder
  # fixtures and appliances
  - DeskLamp FloorLamp: lamp, light, lamplight, lamp light, lantern
  - DeskLamp FloorLamp: desk lamp, table lamp, small lamp, reading lamp, bedside lamp, desklamp
  - FloorLamp DeskLamp: floor lamp, tall lamp, standing lamp, floorlamp, standard lamp
  - Faucet: faucet, tap, water, spigot
  - LightSwitch: light switch, lightswitch
  - Television: television, tv, tv set, telly
  - HousePlant: plant, house plant, houseplant, potted plant
  - Window: window
  - Mirror: mirror
  - Painting: painting, picture
  # misspellings and longer phrasings
  - Fridge: refridgerator
  - DeskLamp: desk light
  - WineBottle: bottle of wine
