# The seed's tabletop Objects scene (reference: scenes/get_info_objects.json, RCareWorld/Unity).
# Positions are the reference's Unity (X, Z) ground-plane coordinates; the builder maps them to ours with
#   x = scale * (X - X0), y = scale * (Z - Z0)   (x: user's right, y: away from the user, z: up; metres)
# and rests every object on the table. `scale` 0.6 shrinks the seed's layout and object sizes uniformly so the
# Panda reaches everything from above and its fingers (8 cm opening) fit across every graspable object: the
# seed's 10 cm red cube becomes 6 cm, its 10 cm sphere 6 cm. Geometry sizes below are already scaled (MuJoCo
# half-sizes, metres); other objects use real-world sizes of the YCB-like models times 0.6.
scene: objects
scale: 0.6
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
table: {height: 0.75, x_range: [-0.6, 0.6], y_range: [-0.24, 0.30]}
# The Panda stands on the far side (+y), facing the user (its base x axis points to -y), as the seed's Kinova
# did. Its base rides a rail just behind the table's far edge (a slide joint the IK drives as an eighth arm
# joint): a fixed base reaches top-down only a ring 0.28-0.80 m around it, which misses the table's ends and the
# floor beyond them (measured: benchmarks/reach.py --fixed). The table (once y -0.32..0.56, running under the
# robot) now spans the seed's layout with 15-20 cm to spare on either side, so that the floor past its near edge
# lies inside that ring too and its centre is the layout's.
robot:
  base: [0.0, 0.44]
  yaw_deg: -90
  rail: {axis: [1, 0], range: [-0.62, 0.62], max_speed: 0.4}
  home_q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # Franka "ready" pose; the rail's home is 0
# What the arm reaches pointing down (sim/reach.py; tests/test_sim_reach.py checks every point of a grid):
# the seed layout's footprint (every object's reference position + margin) from rest_z above the table top up
# to `above` higher, and floor drop strips drop_gap metres past the named table edges. The workspace the
# validator and get_info state is the bounding box of these regions.
reach:
  margin: 0.04
  rest_z: 0.01
  above: 0.34
  drop_gap: [0.02, 0.07]
  drop_zones: [{name: left, edge: x_lo}, {name: right, edge: x_hi}, {name: near, edge: y_lo}]
cameras:
  - {name: main, pos: [0.0, -0.85, 1.3], look_at: [0.0, 0.1, 0.78], fovy: 50}
  - {name: top, pos: [0.0, 0.08, 2.1], look_at: [0.0, 0.081, 0.75], fovy: 45}
  - {name: side, pos: [1.25, 0.05, 1.15], look_at: [0.0, 0.05, 0.8], fovy: 45}
free_camera: {azimuth: 90, elevation: -30}
objects:
  - name: Banana1
    unity: [-1.1290000677108765, -0.26899999380111694]
    unity_yaw_deg: 270.0
    color: yellow
    shape: banana
    size_class: medium
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.06
    friction: 1.0
    grip_squeeze: 0.015
    geoms:
      - {type: capsule, size: [0.012], fromto: [-0.03, 0, 0, 0.03, 0, 0]}
      - {type: capsule, size: [0.010], fromto: [0.03, 0, 0, 0.055, 0.008, 0.006]}
      - {type: capsule, size: [0.010], fromto: [-0.03, 0, 0, -0.055, 0.008, 0.006]}
  - name: Banana2
    unity: [-1.6709991693496704, -0.5180003643035889]
    unity_yaw_deg: 217.34518432617188
    color: yellow
    shape: banana
    size_class: medium
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.06
    friction: 1.0
    grip_squeeze: 0.015
    geoms:
      - {type: capsule, size: [0.012], fromto: [-0.03, 0, 0, 0.03, 0, 0]}
      - {type: capsule, size: [0.010], fromto: [0.03, 0, 0, 0.055, 0.008, 0.006]}
      - {type: capsule, size: [0.010], fromto: [-0.03, 0, 0, -0.055, 0.008, 0.006]}
  - name: Cube1
    unity: [-1.1269986629486084, -0.5480003356933594]
    unity_yaw_deg: 45.0
    color: red
    shape: cube
    size_class: large
    categories: [toy, block]
    graspable: true
    surface: true
    mass: 0.12
    friction: 1.0
    geoms:
      - {type: box, size: [0.03, 0.03, 0.03]}
  - name: Cube2
    unity: [-0.6689990162849426, -0.5279984474182129]
    unity_yaw_deg: 340.0
    color: blue
    shape: cube
    size_class: medium
    categories: [toy, block]
    graspable: true
    surface: true
    mass: 0.06
    friction: 1.0
    geoms:
      - {type: box, size: [0.0225, 0.0225, 0.0225]}
  - name: Cube3
    unity: [-0.8109991550445557, -0.27899813652038574]
    unity_yaw_deg: 0.0
    color: green
    shape: cube
    size_class: small
    categories: [toy, block]
    graspable: true
    surface: true
    mass: 0.025
    friction: 1.0
    geoms:
      - {type: box, size: [0.015, 0.015, 0.015]}
  - name: Crackers
    unity: [-0.6110001802444458, -0.3349992632865906]
    unity_yaw_deg: 270.0
    color: red
    shape: box
    size_class: large
    categories: [food, snack]
    graspable: true
    surface: false
    mass: 0.1
    friction: 1.0
    grip_squeeze: 0.015
    # Standing upright, 9.6 cm wide, 3.6 cm deep, 12.6 cm tall; the fingers close across its depth.
    geoms:
      - {type: box, size: [0.048, 0.018, 0.063]}
  - name: Orange
    unity: [-1.7690000534057617, -0.32180601358413696]
    unity_yaw_deg: 90.0
    color: orange
    shape: sphere
    size_class: small
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.05
    friction: 1.0
    rolling: 0.002
    geoms:
      - {type: sphere, size: [0.0225]}
  - name: Can
    unity: [-1.4209998846054077, -0.3490000069141388]
    unity_yaw_deg: 90.0
    color: blue
    shape: cylinder
    size_class: small
    categories: [drink, container]
    graspable: true
    surface: false
    mass: 0.08
    friction: 1.0
    rolling: 0.002
    geoms:
      - {type: cylinder, size: [0.0205, 0.0305]}
  - name: Apple
    unity: [-0.9403208494186401, -0.4129999876022339]
    unity_yaw_deg: 90.0
    color: red
    shape: sphere
    size_class: small
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.05
    friction: 1.0
    rolling: 0.002
    geoms:
      - {type: ellipsoid, size: [0.023, 0.023, 0.021]}
      - {type: cylinder, size: [0.002, 0.005], pos: [0, 0, 0.024], color: brown}
  - name: Sphere
    unity: [-1.4119999408721924, -0.5770000219345093]
    unity_yaw_deg: 0.0
    color: green
    shape: sphere
    size_class: large
    categories: [toy, ball]
    graspable: true
    surface: false
    mass: 0.06
    friction: 1.0
    rolling: 0.002
    geoms:
      - {type: sphere, size: [0.03]}
