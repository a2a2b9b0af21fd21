# What each ALFRED type is, written from general knowledge: what it is, what it is for, what it is
# made of and looks like, and where it is usually found. The offline reasoner matches a phrase the
# vocabulary does not name ("something you would cut bread with") to the scene's types by the
# meaning of these lines (workbench.language.meaning). One line per type of alfred.yaml's objects
# and thor_extra; a sliced piece is described by its source ("a slice of ...").
AlarmClock: a small clock with an alarm that rings to wake you up in the morning; kept on a nightstand or desk beside the bed
Apple: a round crisp fruit, red or green, eaten raw or baked into pies; kept in a fruit bowl or the fridge
ArmChair: a padded chair with arms for one person to sit and relax in; found in a living room
BaseballBat: a long rounded club, usually wooden or aluminium, swung to hit a baseball in a game
BasketBall: a large orange rubber ball bounced and thrown through a hoop in the game of basketball
Bathtub: a long tub you fill with water to take a bath and wash your body; in a bathroom
BathtubBasin: the hollow inside of a bathtub where the bath water goes
Bed: a large piece of furniture with a mattress, sheets and pillows, for sleeping and lying down; in a bedroom
Blinds: slats over a window that are tilted or drawn to block out the sunlight
Book: printed pages bound between covers, for reading a story or learning; kept on a shelf or a desk
Boots: a pair of sturdy shoes that cover the ankle, worn outdoors in rain, mud or snow
Bowl: a round deep dish for serving soup, cereal, salad or fruit
Box: a cardboard container with flaps, for packing, storing and carrying things
Bread: a baked loaf made of flour and yeast, sliced for toast and sandwiches
ButterKnife: a small blunt table knife with a rounded edge that is not sharp, for spreading butter or jam
CD: a shiny thin plastic disc that stores music, films or data
Cabinet: a cupboard with a door, built into the wall or under the counter, for storing dishes and supplies
Candle: a stick of wax with a wick that is lit to give a small flame, light and a nice smell
Cart: a small trolley on wheels for moving or holding things
CellPhone: a mobile phone for calling, texting and the internet; a small glass touch screen you carry in a pocket
Chair: a seat with a back and four legs for one person, used at a table or desk
Cloth: a soft piece of fabric or rag for wiping, dusting and cleaning surfaces
CoffeeMachine: a kitchen appliance that brews hot coffee into a cup or mug
CoffeeTable: a low table in front of a sofa in the living room, for drinks, magazines and the remote
CounterTop: the flat work surface of a kitchen or bathroom counter, where food is prepared and things are set down
CreditCard: a small plastic card used to pay for things instead of cash; kept in a wallet
Cup: a small drinking vessel, often glass or plastic, for water or juice
Curtains: hanging panels of fabric drawn across a window for privacy and to keep out the light
Desk: a table with drawers for working, writing and studying at, with a computer or books on it
DeskLamp: a small electric lamp that stands on a desk or table and gives light for reading
DiningTable: a large table where people sit together to eat meals
DishSponge: a soft sponge for washing dishes and scrubbing pots at the sink
Drawer: a box-shaped compartment that slides in and out of a desk, dresser or cabinet, for storing small things
Dresser: a chest of drawers in a bedroom where clothes are kept, with a flat top
Egg: an oval shelled food laid by a hen, cracked and cooked for breakfast or baking; kept in the fridge
FloorLamp: a tall electric lamp that stands on the floor to light a room
Footstool: a low stool to rest your feet on while sitting
Fork: a metal eating utensil with prongs, for picking up food and eating
Fridge: a tall cold appliance, the refrigerator, that keeps food and drinks chilled; in the kitchen
GarbageCan: a bin for trash and rubbish you throw away
Glassbottle: a glass bottle for holding water, oil or other liquids
HandTowel: a small towel for drying your hands, hung beside the bathroom sink
HandTowelHolder: a ring or bar on the wall beside the sink where the hand towel hangs
HousePlant: a green potted plant with leaves, grown indoors and watered
Kettle: a metal pot with a spout and handle for boiling water for tea; on the stove
KeyChain: a ring holding keys for the house or car door locks
Knife: a sharp metal blade with a handle, for cutting and slicing bread, meat, fruit and vegetables
Ladle: a deep long-handled spoon for scooping and serving soup from a pot
Laptop: a portable computer with a keyboard and screen that folds shut
LaundryHamper: a basket where dirty clothes are collected before washing
LaundryHamperLid: the lid of a laundry basket
Lettuce: a leafy green vegetable, the main part of a salad
LightSwitch: a switch on the wall that turns the room's lights on and off
Microwave: a kitchen appliance that heats, warms and cooks food quickly
Mirror: a sheet of reflective glass on the wall to see yourself in
Mug: a large ceramic cup with a handle for hot drinks like coffee and tea
Newspaper: folded printed sheets of daily news to read
Ottoman: a padded low seat or footrest without a back, in the living room
Painting: a framed picture painted on canvas, hung on the wall as decoration
Pan: a shallow metal frying pan with a long handle for frying eggs and pancakes on the stove
PaperTowel: a sheet of absorbent paper for wiping up spills
PaperTowelRoll: a roll of absorbent paper towels for wiping up spills in the kitchen
Pen: a writing tool with ink, for writing and signing on paper
Pencil: a wooden writing and drawing tool with graphite lead and an eraser
PepperShaker: a small container with holes for sprinkling ground black pepper on food
Pillow: a soft cushion to rest your head on while sleeping; on a bed or sofa
Plate: a flat round dish to serve and eat food from
Plunger: a rubber cup on a handle, for clearing a blocked toilet or drain; kept beside the toilet
Poster: a large printed picture hung on the wall
Pot: a deep round cooking pot with handles for boiling water, pasta and soup on the stove
Potato: a starchy brown root vegetable, boiled, baked, mashed or fried
RemoteControl: a small handheld device with buttons for changing the channel and the volume of the television from a distance
Safe: a strong locked metal box for keeping money and valuables secure
SaltShaker: a small container with holes for sprinkling salt on food
ScrubBrush: a brush with stiff bristles for scrubbing and cleaning the toilet, tub or floor
Shelf: a flat board on a wall or in a bookcase for displaying and storing things
ShowerDoor: the glass door of a shower stall
ShowerGlass: the glass panel of a shower
SideTable: a small table beside a sofa or bed, for a lamp, a drink or a book
Sink: a basin with a faucet for washing hands and dishes
SinkBasin: the bowl of a sink where water runs and dishes and hands are washed
SoapBar: a solid bar of soap for washing your hands and body
SoapBottle: a pump bottle of liquid soap for washing hands, beside the sink
Sofa: a long upholstered couch that seats several people in the living room
Spatula: a flat flexible turner on a handle, for flipping pancakes, eggs and burgers in a pan
Spoon: a utensil with a small shallow bowl on a handle, for eating soup and stirring
SprayBottle: a plastic bottle with a trigger that sprays cleaning liquid or water
Statue: a small sculpted figure of stone, metal or ceramic, displayed as decoration
StoveBurner: a heating ring on top of the stove where pots and pans are put to cook
StoveKnob: a dial on the stove that turns a burner on and off
TVStand: a low cabinet that the television stands on
TeddyBear: a soft stuffed toy bear that children cuddle
Television: a TV, a screen for watching shows, films and channels, in the living room
TennisRacket: a racket with a stringed oval frame and a handle, swung to hit a tennis ball
TissueBox: a box of soft paper tissues for blowing your nose
Toaster: a small kitchen appliance that browns slices of bread into toast
Toilet: a bathroom fixture with a bowl and seat that flushes waste away
ToiletPaper: a roll of soft paper for wiping yourself after using the toilet; a spare roll is kept nearby
ToiletPaperHanger: the holder on the wall beside the toilet where the toilet paper roll hangs
ToiletPaperRoll: a roll of toilet paper, or its empty cardboard tube
Tomato: a round red juicy fruit used in salads, sauces and sandwiches
Towel: a large absorbent bath towel for drying your body after a shower
TowelHolder: a bar or ring on the bathroom wall where towels hang
Vase: a decorative container, often glass or ceramic, for holding cut flowers
Watch: a small clock worn on a strap around the wrist to tell the time
WateringCan: a container with a long spout for pouring water on plants
Window: an opening in the wall with glass panes that lets in light and air
WineBottle: a tall glass bottle that holds wine
Faucet: the tap above a sink that turns the running water on and off
