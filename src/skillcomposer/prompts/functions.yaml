# How the coder and evaluator prompts show functions: one short line each. The full descriptions stay in
# program/primitives.json (the tool schemas and the docs use them); a function missing here is shown with the
# first sentence of its own description.
hidden:
  # The scene is already in the prompt and a program runs without looking, so the observation primitive only
  # costs prompt tokens. (The validator still accepts it.)
  - get_info
primitives:
  move_to_object: move the gripper to an object's centre plus the offset (default 0.1 m above it) without touching it
  grasp_object: pick the object up with the fingers and lift it by lift_height; the gripper must be empty
  release_object: put the held object down on whatever is below the gripper, open, move up (lift_before_release drops it from lift_height higher)
  move_to_position: move the gripper and what it holds to x, y, z (world frame; relative=true for offsets from where it is)
