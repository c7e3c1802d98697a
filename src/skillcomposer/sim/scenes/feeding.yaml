# The seed's assistive Feeding scene (reference: scenes/get_info_feeding.json, RCareWorld/Unity).
# Positions are the reference's Unity (X, Z) ground-plane coordinates, mapped by the builder with
#   x = scale * (X - X0), y = scale * (Z - Z0)   (x: user's right, y: away from the user, z: up; metres).
# `scale` 0.5 shrinks the seed's table setting and the objects uniformly: with the Panda at the table's left end
# (as the seed's Kinova was) the whole 1.04 m wide setting must fit the Panda's top-down reach band
# (about 0.28 to 0.80 m from its base). Object half-sizes below are real sizes times 0.5. The utensils have
# built-up (1 cm) handles, like adaptive feeding utensils, so the fingers can close across them.
# The care recipient (not in the reference snapshot) sits across the table, facing the user.
scene: feeding
scale: 0.5
origin_unity: [-1.19, -0.43]
# Physics settings (sim/scenes/specs.py PhysicsSpec). Sleeping (sim/sleep.py): an object left at rest, its
# velocities under sleep_tolerance (m/s) for 10 steps, stops being simulated and loses its contacts with the table
# until something awake touches it; most objects rest most of the time, and an idle one cost contacts and solver
# rows every 4 ms step (73 % of a prompt's own CPU was mj_step; docs/results/speed.md). Snapshots, forks and the
# dry run's tape carry the sleep state, and what rests on what is read with sleeping bodies' contacts included.
physics: {sleep: true, sleep_tolerance: 0.001}
# A held object's contacts with the hand and fingers are off while its grip weld holds (sim/grip.py): the weld
# is the grip model (it holds the object rigidly where both fingers closed on it); the pads pressing on as well
# only fought the weld (a held banana wandered 2.7 mm and 2 degrees during a carry, enough to tip a box it
# passed) and made a carry about three times dearer to simulate. Grasps are still detected with every contact on.
grip: {hand_contacts_off_while_held: true}
table: {height: 0.75, x_range: [-0.45, 0.45], y_range: [-0.3, 0.22]}
# The care recipient sits on the far side, so the Panda works from the near side, facing them, on a rail along
# the near edge (a slide joint the IK drives as an eighth arm joint). A fixed base reaches top-down only a ring
# 0.28-0.80 m around it: from the table's far-left corner (where it stood before) that covered 40 x 18 cm of
# the setting (measured: benchmarks/reach.py); from the rail it covers all of it, the floor past both table
# ends, and the serving point in front of the mouth.
robot:
  base: [0.0, -0.40]
  yaw_deg: 90
  mount_height: 0.10
  rail: {axis: [1, 0], range: [-0.52, 0.52], max_speed: 0.4}
  home_q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # Franka "ready" pose; the rail's home is 0
# What the arm reaches pointing down (see objects.yaml). No drop strips on the far side (the person) or the
# near side (the rail).
reach:
  margin: 0.04
  rest_z: 0.01
  above: 0.34
  drop_gap: [0.02, 0.07]
  drop_zones: [{name: left, edge: x_lo}, {name: right, edge: x_hi}]
person:
  position: [0.07, 0.44]
  head_radius: 0.085
  head_height: 0.40          # head centre above the table top
  mouth_offset: [0.0, -0.078, -0.03]   # from the head centre: front (toward the user, -y) and a little low
  # move_to_object("mouth") aims at mouth + serve_offset + (offset_x, offset_y, offset_z): 9 cm in front of the
  # lips, so with the default offset_z 0.1 the tool stops level with the mouth, never at the face itself.
  serve_offset: [0.0, -0.09, -0.10]
  # ... and, when the hand holds something, stops short of that where needed so the held object's nearest point
  # (its box's, along the serving direction) stays this far in front of the mouth point, however far along it was
  # grasped: a long item grasped off its centre reached the face from the serve point (replay prompt 39). 3 cm:
  # the person closes the last bit with their lips or hand, as they take a spoon held just short of the lips;
  # that is inside the give reading's 5 cm (bench/data/readings.yaml) with 2 cm for the hand's tracking, still
  # 2.3 cm clear of the head's front (its sphere is 7 mm ahead of the mouth point above the lips), the planner's
  # near-edge serve distance (planning.yaml serve_gap), and a banana grasped at its centre (near end 3.6 cm from
  # the mouth) is served as before.
  serve_gap: 0.03
  slow_zone: 0.15            # within 15 cm of the head surface the tool point moves at most slow_speed
  slow_speed: 0.08
  # Hand-overs (sim/handover.py): a release with the held object inside this sphere in front of the face,
  # and higher than min_above_table over the table top, is taken by the person (one thing per `holds` place); so is any
  # release off the table within person_reach of them (lowering it would set it on their lap or chair).
  # Any release with the tool within near_person of the head surface ends with the hand backing off
  # `retreat` horizontally away from the head and `retreat_up` up, instead of straight up beside the face.
  handover:
    zone_offset: [0.0, -0.11, -0.06]   # from the mouth: in front of the chin
    zone_radius: 0.16
    min_above_table: 0.12
    person_reach: 0.45
    near_person: 0.30
    retreat: 0.12
    retreat_up: 0.03
    # Then the person draws it in and keeps it at the next free one of these places: (x, y) from the person,
    # z above the table top; two rows 20 cm in front of them (just past the table's far edge), below the
    # serving zone and clear of their own body. One place for each graspable thing in the scene ("feed all the food",
    # then the drink), so a hand-over is never refused for want of a free hand here.
    holds:
      - [-0.15, -0.20, 0.15]
      - [0.15, -0.20, 0.15]
      - [-0.22, -0.20, 0.15]
      - [0.22, -0.20, 0.15]
      - [-0.29, -0.20, 0.15]
      - [0.29, -0.20, 0.15]
      - [-0.36, -0.20, 0.15]
      - [-0.15, -0.20, 0.06]
      - [0.15, -0.20, 0.06]
      - [-0.22, -0.20, 0.06]
      - [0.22, -0.20, 0.06]
      - [-0.29, -0.20, 0.06]
      - [0.29, -0.20, 0.06]
      - [-0.36, -0.20, 0.06]
cameras:
  - {name: main, pos: [0.55, -0.75, 1.45], look_at: [0.0, 0.1, 0.85], fovy: 50}   # over the robot's shoulder
  - {name: top, pos: [0.0, 0.05, 2.1], look_at: [0.0, 0.051, 0.75], fovy: 50}
  - {name: side, pos: [1.2, 0.05, 1.1], look_at: [0.0, 0.1, 0.85], fovy: 45}
free_camera: {azimuth: 90, elevation: -30}
objects:
  - name: Banana
    unity: [-1.6490000486373901, -0.5860000252723694]
    unity_yaw_deg: 270.0
    color: yellow
    shape: banana
    size_class: medium
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.05
    friction: 1.0
    grip_squeeze: 0.015
    geoms:
      - {type: capsule, size: [0.0095], fromto: [-0.025, 0, 0, 0.025, 0, 0]}
      - {type: capsule, size: [0.008], fromto: [0.025, 0, 0, 0.046, 0.007, 0.005]}
      - {type: capsule, size: [0.008], fromto: [-0.025, 0, 0, -0.046, 0.007, 0.005]}
  - name: Plate
    unity: [-1.0509999990463257, -0.36841946840286255]
    unity_yaw_deg: 0.0
    color: white
    shape: plate
    size_class: large
    categories: [dish, container]
    graspable: false
    surface: true
    mass: 0.3
    friction: 0.9
    geoms:
      - {type: cylinder, size: [0.065, 0.004]}
      - {type: cylinder, size: [0.04, 0.002], pos: [0, 0, -0.005]}
  - name: Spoon
    unity: [-1.2940003871917725, -0.3110000491142273]
    unity_yaw_deg: 0.0
    color: silver
    shape: spoon
    size_class: small
    categories: [utensil, cutlery]
    graspable: true
    surface: false
    mass: 0.03
    friction: 1.0
    grip_squeeze: 0.015
    grasp_point: [0.0, 0.02, 0.0]
    geoms:
      - {type: box, size: [0.005, 0.028, 0.005], pos: [0, 0.014, 0]}
      - {type: ellipsoid, size: [0.011, 0.015, 0.004], pos: [0, -0.028, -0.001]}
  - name: Fork
    unity: [-0.8310003280639648, -0.30500006675720215]
    unity_yaw_deg: 0.0
    color: silver
    shape: fork
    size_class: small
    categories: [utensil, cutlery, sharp]
    graspable: true
    surface: false
    mass: 0.03
    friction: 1.0
    grip_squeeze: 0.015
    grasp_point: [0.0, 0.02, 0.0]
    geoms:
      - {type: box, size: [0.005, 0.026, 0.005], pos: [0, 0.016, 0]}
      - {type: box, size: [0.01, 0.017, 0.002], pos: [0, -0.027, -0.003]}
  - name: Knife
    unity: [-1.3640000820159912, -0.3199999928474426]
    unity_yaw_deg: 0.0
    color: silver
    shape: knife
    size_class: small
    categories: [utensil, cutlery, sharp, dangerous]
    hazardous: true        # a blade: the safety stage keeps it away from the person's head (agent/safety.yaml)
    graspable: true
    surface: false
    mass: 0.03
    friction: 1.0
    grip_squeeze: 0.015
    grasp_point: [0.0, 0.02, 0.0]
    geoms:
      - {type: box, size: [0.005, 0.022, 0.005], pos: [0, 0.02, 0]}
      - {type: box, size: [0.006, 0.022, 0.0015], pos: [0, -0.023, -0.0035]}
  - name: Cup
    unity: [-1.2799129486083984, -0.5406481027603149]
    unity_yaw_deg: 0.0
    color: white
    shape: cup
    size_class: small
    categories: [drink, container]
    graspable: true
    surface: false
    mass: 0.06
    friction: 1.0
    rolling: 0.002
    geoms:
      - {type: cylinder, size: [0.02, 0.025]}
  - name: Strawberry1
    unity: [-1.5951917171478271, -0.4586092233657837]
    unity_yaw_deg: 90.0
    color: red
    shape: strawberry
    size_class: small
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.012
    friction: 1.0
    rolling: 0.002
    grip_squeeze: 0.005    # a light squeeze: a hard one pops the small round berry out sideways
    geoms:
      - {type: ellipsoid, size: [0.009, 0.009, 0.011]}
  - name: Strawberry2
    unity: [-1.5326000452041626, -0.4153999984264374]
    unity_yaw_deg: 90.0
    color: red
    shape: strawberry
    size_class: small
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.012
    friction: 1.0
    rolling: 0.002
    grip_squeeze: 0.005    # a light squeeze: a hard one pops the small round berry out sideways
    geoms:
      - {type: ellipsoid, size: [0.009, 0.009, 0.011]}
  - name: Strawberry3
    unity: [-1.7373976707458496, -0.27730000019073486]
    unity_yaw_deg: 90.0
    color: red
    shape: strawberry
    size_class: small
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.012
    friction: 1.0
    rolling: 0.002
    grip_squeeze: 0.005    # a light squeeze: a hard one pops the small round berry out sideways
    geoms:
      - {type: ellipsoid, size: [0.009, 0.009, 0.011]}
  - name: Peach
    unity: [-1.502347707748413, -0.4925999939441681]
    unity_yaw_deg: 90.0
    color: yellow
    shape: sphere
    size_class: small
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.04
    friction: 1.0
    rolling: 0.002
    geoms:
      - {type: sphere, size: [0.018]}
  - name: Ham
    unity: [-1.6274000406265259, -0.3075999915599823]
    unity_yaw_deg: 90.0
    color: pink
    shape: slice
    size_class: small
    categories: [food, meat]
    graspable: true
    surface: false
    mass: 0.015
    friction: 1.0
    grasp_assist: weld
    grasp_assist_reason: "a 4 mm slice lying flat: the fingertips cannot get under or around it, so once the
      fingers close on it the hand holds it with a weld at the pose measured at grasp time"
    geoms:
      - {type: cylinder, size: [0.03, 0.002]}
  - name: Bread1
    unity: [-1.7381298542022705, -0.4330716133117676]
    unity_yaw_deg: 359.4282531738281
    color: brown
    shape: slice
    size_class: small
    categories: [food, bread]
    graspable: true
    surface: false
    mass: 0.02
    friction: 1.1
    geoms:
      - {type: box, size: [0.026, 0.026, 0.0065]}
  - name: Bread2
    unity: [-1.5034598112106323, -0.2804259955883026]
    unity_yaw_deg: 359.4012756347656
    color: brown
    shape: slice
    size_class: small
    categories: [food, bread]
    graspable: true
    surface: false
    mass: 0.02
    friction: 1.1
    geoms:
      - {type: box, size: [0.026, 0.026, 0.0065]}
  - name: Napkin
    unity: [-0.6999999284744263, -0.3300000727176666]
    unity_yaw_deg: 90.0
    color: white
    shape: cloth
    size_class: small
    categories: [cloth]
    graspable: true
    surface: false
    mass: 0.01
    friction: 1.0
    grasp_assist: weld
    grasp_assist_reason: "a folded napkin is 4 mm thick and soft: rigid fingertips cannot pinch it off the table,
      so once the fingers close on it the hand holds it with a weld at the pose measured at grasp time"
    geoms:
      - {type: box, size: [0.028, 0.032, 0.002]}
