# The seed's early practice scene with three bananas (reference: scenes/get_info.json, first snapshot; the
# reference names them "Banana 1".."Banana 3", here Banana1..Banana3 as in the Objects scene).
# Mapping and scale as in objects.yaml: x = scale * (X - X0), y = scale * (Z - Z0).
scene: bananas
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
table: {height: 0.75, x_range: [-0.5, 0.45], y_range: [-0.24, 0.30]}
# The Panda on a rail along the far edge, facing the user, as in the Objects scene (see objects.yaml: a fixed
# base at the table's left end reaches neither the right end nor the floor past it).
robot:
  base: [-0.05, 0.44]
  yaw_deg: -90
  rail: {axis: [1, 0], range: [-0.52, 0.57], max_speed: 0.4}
  home_q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # Franka "ready" pose; the rail's home is 0
reach:   # see objects.yaml
  margin: 0.04
  rest_z: 0.01
  above: 0.34
  drop_gap: [0.02, 0.07]
  drop_zones: [{name: left, edge: x_lo}, {name: right, edge: x_hi}, {name: near, edge: y_lo}]
cameras:
  - {name: main, pos: [0.0, -0.85, 1.3], look_at: [-0.1, 0.1, 0.78], fovy: 50}
  - {name: top, pos: [-0.1, 0.05, 2.1], look_at: [-0.1, 0.051, 0.75], fovy: 45}
  - {name: side, pos: [1.2, 0.05, 1.15], look_at: [-0.1, 0.05, 0.8], fovy: 45}
free_camera: {azimuth: 90, elevation: -30}
objects:
  - name: Banana1
    unity: [-1.3349930047988892, -0.23399996757507324]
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
    geoms: &banana
      - {type: capsule, size: [0.012], fromto: [-0.03, 0, 0, 0.03, 0, 0]}
      - {type: capsule, size: [0.010], fromto: [0.03, 0, 0, 0.055, 0.008, 0.006]}
      - {type: capsule, size: [0.010], fromto: [-0.03, 0, 0, -0.055, 0.008, 0.006]}
  - name: Banana2
    unity: [-1.2869986295700073, -0.5209968090057373]
    unity_yaw_deg: 217.3490753173828
    color: yellow
    shape: banana
    size_class: medium
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.06
    friction: 1.0
    grip_squeeze: 0.015
    geoms: *banana
  - name: Banana3
    unity: [-1.623000144958496, -0.39599308371543884]
    unity_yaw_deg: 356.3
    color: yellow
    shape: banana
    size_class: medium
    categories: [fruit, food]
    graspable: true
    surface: false
    mass: 0.06
    friction: 1.0
    grip_squeeze: 0.015
    geoms: *banana
