"""What the offline reasoner knows about household words: synonyms, cue words, prepositions.

The tables are general ALFRED domain knowledge (``DOMAIN.md``) and everyday English, never
answers for particular instructions. Names are grounded against the scene's vocabulary at run
time (:func:`workbench.llm.offline.language.Grounder`), so a word maps to the first of its
candidate types that the scene actually has.
"""

from __future__ import annotations

import re

from workbench.llm.offline.affordances import words

# ---------------------------------------------------------------------------------------------
# Synonyms: phrase (lower case, singular) -> candidate types, preferred first.
# ---------------------------------------------------------------------------------------------
_SYN: dict[str, tuple[str, ...]] = {}


def _add(types: str, *phrases: str) -> None:
    cands = tuple(types.split())
    for p in phrases:
        _SYN[p] = cands


# small objects
_add("AlarmClock", "alarm clock", "alarm", "clock", "alarmclock")
_add("Apple", "apple", "fruit")
_add("BaseballBat", "baseball bat", "bat", "baseball")
_add("BasketBall", "basketball", "basket ball", "ball")
_add("Book", "book", "textbook", "novel", "notebook")
_add("Bowl", "bowl", "dish bowl", "glass bowl")
_add("Bowl Box Pot Cup", "container")
_add("Box", "box", "cardboard box", "carton", "package")
_add("Bread", "bread", "loaf", "loaf of bread", "bun", "roll of bread")
_add("ButterKnife", "butter knife", "butterknife", "table knife", "dinner knife")
_add("CD", "cd", "disc", "disk", "dvd", "compact disc", "cds")
_add("Candle", "candle", "candlestick")
_add("CellPhone", "cell phone", "cellphone", "phone", "mobile phone", "smartphone", "mobile")
_add("Cloth", "cloth", "rag", "washcloth", "wash cloth", "dish cloth", "dishcloth")
_add("CreditCard", "credit card", "card", "bank card", "debit card", "creditcard")
_add("Cup Mug", "cup")
_add(
    "Cup",
    "glass",
    "wine glass",
    "martini glass",
    "drinking glass",
    "glass cup",
    "wine cup",
    "tumbler",
)
_add("DishSponge", "sponge", "dish sponge", "dishsponge", "scrubber")
_add("Egg", "egg")
_add("Fork", "fork")
_add("Glassbottle", "glass bottle", "glassbottle")
_add("HandTowel Towel Cloth", "towel", "hand towel", "handtowel")
_add("Kettle", "kettle", "tea kettle", "teakettle", "teapot", "tea pot")
_add("KeyChain", "key chain", "keychain", "key", "keys", "set of keys", "key ring", "keyring")
_add("Knife ButterKnife", "knife", "kitchen knife", "bread knife", "large knife", "sharp knife")
_add("Ladle", "ladle", "laddle", "soup ladle", "scoop", "ice cream scoop", "serving spoon")
_add("Laptop", "laptop", "lap top", "computer", "notebook computer", "laptop computer")
_add(
    "Lettuce",
    "lettuce",
    "cabbage",
    "head of lettuce",
    "lettuce head",
    "salad",
    "green vegetable",
    "leafy vegetable",
    "leafy green",
)
_add("Mug", "mug", "coffee mug", "coffee cup", "tea cup", "teacup")
_add("Newspaper", "newspaper", "paper", "news paper", "newsletter", "magazine")
_add("Pan", "pan", "frying pan", "skillet", "sauce pan", "saucepan", "fry pan")
_add("PaperTowel PaperTowelRoll", "paper towel", "paper towels", "roll of paper towels")
_add("Pen", "pen", "ballpoint", "marker")
_add("Pencil", "pencil")
_add("PepperShaker", "pepper shaker", "pepper", "peppershaker", "pepper grinder")
_add("Pillow", "pillow", "cushion", "throw pillow")
_add("Plate", "plate", "dish", "saucer", "tray", "platter")
_add("Plunger", "plunger")
_add("Pot", "pot", "cooking pot", "stock pot", "stockpot")
_add("Potato", "potato", "spud")
_add(
    "RemoteControl",
    "remote control",
    "remote",
    "controller",
    "tv remote",
    "remotecontrol",
    "clicker",
)
_add("SaltShaker", "salt shaker", "salt", "saltshaker")
_add("SaltShaker PepperShaker", "shaker")
_add("ScrubBrush", "scrub brush", "brush", "toilet brush")
_add("SoapBar", "soap", "bar of soap", "soap bar", "soapbar", "bar")
_add(
    "SoapBottle",
    "soap bottle",
    "soap dispenser",
    "dispenser",
    "lotion",
    "bottle of lotion",
    "pump bottle",
    "hand soap",
    "bottle of soap",
    "liquid soap",
    "shampoo",
    "soapbottle",
    "dish soap",
    "soap container",
)
_add("Spatula", "spatula", "turner")
_add("Spoon", "spoon", "teaspoon", "tablespoon")
_add(
    "SprayBottle",
    "spray bottle",
    "spray",
    "cleaner",
    "spraybottle",
    "bottle of cleaner",
    "bottle of cleaning spray",
    "cleaning spray",
    "spray can",
    "cleaning supply",
)
_add("SprayBottle SoapBottle WineBottle Glassbottle", "bottle")
_add("Statue", "statue", "figurine", "sculpture", "statuette", "figure")
_add("TeddyBear", "teddy bear", "teddy", "stuffed animal", "bear")
_add("TennisRacket", "tennis racket", "tennis racquet", "racket", "racquet")
_add("TissueBox", "tissue box", "tissues", "box of tissues", "box of tissue", "tissue", "kleenex")
_add(
    "ToiletPaper ToiletPaperRoll",
    "toilet paper",
    "roll of toilet paper",
    "toilet paper roll",
    "tp",
    "toilet roll",
    "toiletpaper",
)
_add("Tomato", "tomato")
_add("Vase", "vase", "jar", "urn")
_add("Watch", "watch", "wristwatch", "wrist watch")
_add("WateringCan", "watering can", "watering pot", "wateringcan")
_add("WineBottle", "wine bottle", "bottle of wine", "wine", "winebottle")
_add("Boots", "boots", "boot")
# furniture and places
_add("ArmChair Chair Sofa", "chair", "armchair", "arm chair", "recliner", "sofa chair")
_add("BathtubBasin Bathtub", "bathtub", "bath tub", "tub", "bath", "bathtub basin")
_add("Bed", "bed", "mattress")
_add("Cabinet", "cabinet", "cupboard", "cabinets", "pantry", "kitchen cabinet")
_add("Cart", "cart", "rack", "metal rack", "trolley", "metal shelf", "metal cart")
_add(
    "CoffeeMachine",
    "coffee maker",
    "coffee machine",
    "coffeemaker",
    "coffeemachine",
    "espresso machine",
    "coffee pot maker",
)
_add(
    "CoffeeTable DiningTable SideTable",
    "coffee table",
    "center table",
    "living room table",
    "centre table",
)
_add(
    "CounterTop",
    "counter",
    "countertop",
    "counter top",
    "kitchen counter",
    "island",
    "kitchen island",
    "worktop",
    "bar counter",
    "counters",
)
_add("Desk", "desk", "writing desk", "computer desk", "study table")
_add(
    "DiningTable SideTable CoffeeTable Desk",
    "table",
    "dining table",
    "kitchen table",
    "round table",
    "dinner table",
    "dining room table",
    "diningtable",
)
_add("Drawer", "drawer", "drawers")
_add(
    "Dresser Desk",
    "dresser",
    "bureau",
    "chest of drawers",
    "tv stand",
    "television stand",
    "tv table",
    "tvstand",
    "chest",
)
_add("Fridge", "fridge", "refrigerator", "freezer", "icebox")
_add(
    "GarbageCan",
    "garbage can",
    "garbage",
    "trash",
    "trash can",
    "trashcan",
    "bin",
    "trash bin",
    "garbage bin",
    "recycling bin",
    "recycle bin",
    "waste basket",
    "wastebasket",
    "waste bin",
    "dustbin",
    "rubbish bin",
    "wastepaper basket",
    "basket",
)
_add("HandTowelHolder TowelHolder", "towel holder", "towel rack", "towel ring", "towel bar")
_add("LaundryHamper", "laundry hamper", "hamper", "laundry basket")
_add("Microwave", "microwave", "microwave oven", "oven", "microwaves")
_add(
    "Ottoman Sofa",
    "ottoman",
    "footstool",
    "foot stool",
    "stool",
    "sofa stool",
    "foot rest",
    "footrest",
    "pouf",
    "bench",
)
_add("Safe", "safe", "lockbox", "strongbox")
_add(
    "Shelf",
    "shelf",
    "shelves",
    "shelving",
    "bookshelf",
    "book shelf",
    "shelf rack",
    "entertainment center",
    "bookcase",
    "ledge",
)
_add(
    "SideTable DiningTable",
    "side table",
    "end table",
    "night stand",
    "nightstand",
    "bedside table",
    "night table",
    "bedside",
    "corner table",
    "small table",
    "endtable",
    "sidetable",
    "stand",
)
_add(
    "SinkBasin Sink",
    "sink",
    "sink basin",
    "basin",
    "kitchen sink",
    "bathroom sink",
    "sinkbasin",
    "sinks",
)
_add(
    "Sofa",
    "sofa",
    "couch",
    "couch cushion",
    "sofa cushion",
    "sofa seat",
    "couch seat",
    "loveseat",
    "love seat",
    "settee",
    "divan",
)
_add(
    "StoveBurner",
    "stove",
    "burner",
    "stove burner",
    "stovetop",
    "stove top",
    "range",
    "hob",
    "cooktop",
    "stoveburner",
    "cooker",
    "gas",
    "gas stove",
    "gas cooker",
)
_add("Toaster", "toaster")
_add(
    "Toilet",
    "toilet",
    "toilet tank",
    "water tank",
    "tank",
    "flusher",
    "commode",
    "toilet lid",
    "toilet seat",
)
_add(
    "ToiletPaperHanger",
    "toilet paper holder",
    "toilet paper hanger",
    "toilet paper dispenser",
    "paper holder",
    "holder",
    "roll holder",
)
# fixtures and appliances
_add("DeskLamp FloorLamp", "lamp", "light", "lamplight", "lamp light", "lantern")
_add(
    "DeskLamp FloorLamp",
    "desk lamp",
    "table lamp",
    "small lamp",
    "reading lamp",
    "bedside lamp",
    "desklamp",
)
_add("FloorLamp DeskLamp", "floor lamp", "tall lamp", "standing lamp", "floorlamp", "standard lamp")
_add("Faucet", "faucet", "tap", "water", "spigot")
_add("LightSwitch", "light switch", "lightswitch")
_add("Television", "television", "tv", "tv set")
_add("HousePlant", "plant", "house plant", "houseplant", "potted plant")
_add("Window", "window")
_add("Mirror", "mirror")
_add("Painting", "painting", "picture")

SYNONYMS: dict[str, tuple[str, ...]] = dict(_SYN)
"""Phrase → candidate types (first preferred)."""

NATURALLY_PLURAL: frozenset[str] = words(
    "keys tissues shelves drawers cabinets counters sinks microwaves boots scissors"
)
"""Words that end in -s without meaning "more than one"."""


def split_camel(name: str) -> str:
    """``CoffeeTable`` → ``coffee table``; ``CD`` stays ``cd``."""
    return " ".join(w.lower() for w in re.findall(r"[A-Z]+(?![a-z])|[A-Z]?[a-z]+|\d+", name))


# ---------------------------------------------------------------------------------------------
# Cue words
# ---------------------------------------------------------------------------------------------
HEAT_WORDS: frozenset[str] = (
    words("""heat heated heats heating hot warm warmed warming warms cook cooked cooking cooks
    microwaved microwaving nuke nuked bake baked roast roasted toasted toasty steaming""")
)
COOL_WORDS: frozenset[str] = (
    words("""chill chilled chilling chills cold cool cooled cooling cools refrigerate refrigerated
    refrigerating freeze frozen freezing froze icy iced chilly colder""")
)
CLEAN_WORDS: frozenset[str] = (
    words("""clean cleaned cleaning cleans wash washed washing washes rinse rinsed rinsing rinses wet
    scrub scrubbed scrubbing soak soaked damp sanitize sanitized""")
)
SLICE_WORDS: frozenset[str] = (
    words("""slice sliced slices slicing piece pieces cut cutting chop chopped chopping dice diced
    wedge wedges chunk chunks half halves halved segment quarter quartered portion section""")
)
EXAMINE_WORDS: frozenset[str] = (
    words("""examine examining examines examined inspect inspecting inspects inspected look looking
    looks study studying view viewing observe observing check checking read reading see
    illuminate illuminating""")
)
TWO_WORDS: frozenset[str] = words(
    "two 2 both pair couple another second twice all each several multiple some"
)

TAKE_VERBS: frozenset[str] = (
    words("""pick grab take get fetch retrieve remove lift collect hold holding carry carrying
    grabbing taking picking getting obtain""")
)
PUT_VERBS: frozenset[str] = (
    words("""put place set move bring drop leave throw toss return deliver transfer relocate store
    stow keep stash hang position lay rest putting placing moving setting dropping throwing
    bringing returning relocating organize gather serve dump discard""")
)

DETERMINERS: frozenset[str] = (
    words("""a an the this that these those its it's their his her my your one some any each every
    another other same""")
)

COMMON_WORDS: frozenset[str] = (
    words("""a an the and or then after before while when with without from to in into inside on onto
    at of off out by near beside next under underneath beneath below above over behind front
    top bottom back side left right middle center centre edge end corner part up down away it
    them they both two one three four is are be been being was were this that these those there
    here its it's then so as also again back over first second third last other another same
    turn turning switch switching power use using used yellow blue red green black white grey
    gray brown pink purple orange gold silver silverware clear dark light wooden metal glass
    plastic small large big little tall short long round square empty full dirty new old
    kitchen bathroom bedroom room living wall floor door area spot surface lower upper far
    close closest nearest into onto before after through across against along around between
    is place put move take pick set slice cut heat cool chill wash rinse clean cook warm
    hold carry look examine inspect grab get bring drop leave throw toss return keep""")
)
"""Ordinary words that are never typo-corrected into object names."""

PREPOSITIONS: dict[str, str] = {
    "in": "in",
    "into": "in",
    "inside": "in",
    "within": "in",
    "in to": "in",
    "inside of": "in",
    "on": "on",
    "onto": "on",
    "upon": "on",
    "on to": "on",
    "on top of": "on",
    "atop": "on",
    "at": "at",
    "to": "to",
    "towards": "to",
    "toward": "to",
    "over to": "to",
    "up to": "to",
    "from": "from",
    "out from": "from",
    "away from": "from",
    "off": "from",
    "off of": "from",
    "out of": "from",
    "outside of": "from",
    "under": "under",
    "underneath": "under",
    "beneath": "under",
    "below": "under",
    "by": "near",
    "near": "near",
    "beside": "near",
    "next to": "near",
    "besides": "near",
    "behind": "near",
    "above": "near",
    "in front of": "near",
    "across from": "near",
    "close to": "near",
    "closest to": "near",
    "nearest to": "near",
    "nearest": "near",
    "closest": "near",
    "left of": "near",
    "right of": "near",
    "alongside": "near",
    "against": "near",
    "with": "with",
    "containing": "with",
    "holding": "with",
    "carrying": "with",
    "filled with": "with",
    "of": "of",
    "for": "for",
    "using": "using",
    "via": "using",
}
"""Preposition phrase → role: destination-like (in/on/at/to), source (from), landmark (near),
accompaniment (with), part-of (of)."""

LOCATIVE_NOUNS: frozenset[str] = (
    words("""back top bottom side edge end corner front middle center centre part inside surface lid
    shelf-top left right rear base half area spot section tier level""")
)
"""Nouns that name a part of a place ("the back of the toilet") and are transparent."""
