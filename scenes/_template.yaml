# Scene file template — every field, with its meaning and default. Copy to scenes/<id>.yaml
# (and register the id in workbench/sim/registry.py), or keep the copy anywhere and run it with
# `workbench run|serve --scene path/to/room.yaml`.
# Files whose name starts with "_" are not scenes. Validated by the schema of the file's kind
# (this one: household, workbench/sim/household/schema.py): an unknown key or a bad value is an
# error naming the file, the field and the allowed values.
#
# Units are metres and degrees. World frame: x east, y north, z up; the floor spans
# [0, room.width] x [0, room.depth].
#
# Furniture local frame (used by regions): origin at the footprint centre on the base plane,
# "forward" = out of the front face, "right" = to the right of a person standing in front of it
# and facing it, z up.

kind: household                 # optional (household is the default); a tabletop file says tabletop
id: my-scene-v1                 # required; in scenes/, the file name without .yaml; elsewhere,
                                # any id that is not already a scene's
description: One line shown in the scene list.   # required
rules:                          # required; plain-language rules rendered into the prompts
  - You can hold only one object at a time.

room:                           # required
  width: 6.0                    # extent along x
  depth: 5.0                    # extent along y
  wall_height: 2.4              # default 2.4
  floor_color: [0.78, 0.7, 0.58]   # RGB in [0, 1]
  wall_color: [0.9, 0.9, 0.86]

agent:                          # optional; these are the defaults
  radius: 0.2                   # body radius; furniture is inflated by radius + clearance
  height: 1.4                   # body height
  camera_height: 1.5            # egocentric head camera height
  reach: 1.5                    # interaction distance, horizontal, agent centre to target
  clearance: 0.04               # extra free space kept around the body
  step: 0.05                    # navigation increment (one teleport + physics step)
  speed: 1.5                    # nominal m/s mapping increments to the episode clock
  grid: 0.05                    # occupancy-grid cell size

randomisation:                  # required
  agent_start:                  # the start pose is drawn from this box until the cell is free
    x: [1.5, 4.5]
    y: [0.5, 1.3]
    yaw_deg: [-180, 180]        # default [-180, 180]
  object_yaw_deg: [-10, 10]     # object yaw jitter relative to its receptacle
  dirty_probability: 0.0        # chance a cleanable object not marked dirty starts dirty

furniture:                      # required, at least one entry
  - type: Cabinet               # an ALFRED type name (not a pickupable type)
    id: Cabinet_1               # optional; default <type>_<n> in file order; form <Type>_<n>
    model: cabinet              # optional; default by type. One of: slab (CounterTop),
                                #   cabinet (Fridge, Microwave, Cabinet, Safe: shell + revolute
                                #   door + shelves), drawer (carcass + prismatic drawer), table
                                #   (DiningTable, SideTable, CoffeeTable, Desk), shelf (open
                                #   boards), sink (carcass with a rim), basin (SinkBasin,
                                #   BathtubBasin), bin (GarbageCan), faucet, burner
                                #   (StoveBurner), coffee_machine, lamp (DeskLamp, FloorLamp).
                                # Living rooms, bedrooms, bathrooms: sofa (Sofa), armchair
                                #   (ArmChair): region "seat"; ottoman: "top"; bed (headboard
                                #   at the back, foot forward; color is the duvet's): "top";
                                #   dresser (drawer fronts that do not open): "top"; tv_stand:
                                #   "top"; television (a fixture to stand on a tv_stand);
                                #   toilet: "tank" and "seat" (closed lid); bathtub (Bathtub:
                                #   shell and rim only; set a BathtubBasin, model basin, into
                                #   its opening with its top at the rim, as a SinkBasin sits in
                                #   a Sink: the opening is width - 0.2 by depth - 0.17, its
                                #   centre 0.015 forward of the footprint centre); cart (wire
                                #   shelves): "board_0" (0.14 m), one per shelves entry (one
                                #   midway if none), and the top; towel_holder
                                #   (HandTowelHolder, TowelHolder: a wall bar) and paper_hanger
                                #   (ToiletPaperHanger): one item on the bar / hood. Wall
                                #   fixtures: position z is the bottom of the wall plate.
    position: [1.3, 4.69, 0.0]  # footprint centre x, y; z = base height (0 on the floor,
                                #   0.9 for an appliance standing on a counter)
    facing_deg: -90             # direction the front faces, from +x (90 = +y); default 0
    size: [0.6, 0.6, 0.86]      # width (along right), depth (along forward), height
    color: [0.62, 0.45, 0.3]    # RGB; default grey
    articulation:               # required for openable types (Fridge, Cabinet, Microwave,
                                #   Drawer, Safe), forbidden for the others
      joint: revolute           # revolute (a door; cabinet model) or prismatic (drawer model)
      hinge: left               # revolute: hinge side as seen from the front; default left
      max_deg: 90               # revolute: opening angle; default 90
      door_fraction: 1.0        # revolute: share of the front the door covers; the rest is a
                                #   fixed panel carrying the on/off light (microwave)
      travel: 0.4               # prismatic: how far the drawer slides out
      drawer_height: 0.18       # prismatic: inner height of the drawer box
    shelves: [0.43]             # cabinet/shelf/cart models: heights of interior boards; each
                                #   board and the floor of the shell become placement regions
    deep: false                 # cabinet model: derived regions reach the whole interior depth
                                #   (default: the front 0.3 m, what the agent sees into open)
    regions:                    # optional; null (default) derives regions from the model
      - name: floor
        center: [-0.02, 0.0, 0.02]   # forward, right, height of the supporting surface
        size: [0.5, 0.5]             # extent forward, right
        clearance: 0.4               # free height above the surface; null = unbounded
        inside: true                 # enclosed: hidden while the door/drawer is closed
        max_items: null              # optional cap on the number of objects
        overhang: false              # only the object's centre must lie in the region
        link: base                   # base, or drawer for a drawer's contents
        walled: false                # open-top box (sink basin, bin): seen over its front wall
    initial: {open: false, on: false}   # start open (openables) / switched on (toggleables)

objects:                        # required, at least one entry
  - type: Mug                   # a pickupable ALFRED type with a model in workbench/sim/household/assets.py
    id: Mug_1                   # optional; default <type>_<n>
    candidates: [Cabinet_1, Cabinet]   # furniture ids, or furniture types (any instance);
                                #   each must accept the type (DOMAIN.md §4)
    weights: [2, 1]             # optional relative odds of the candidates; default uniform
    dirty: false                # starts dirty (cleanable types)
    color: [0.25, 0.45, 0.85]   # optional override of the type's colour
    optional: false             # optional; true: left out of play when a seed finds no room for it
