# Facts about the seed's frame that the replay (`skillcomposer bench --replay-reference`) maps from.
# Our side of the mapping (scale, origin, table height) is read from each scene's data file
# (sim/scenes/<scene>.yaml) when the replay runs, so it follows any change to the scenes.
# The seed's primitive defaults are read from the seed's own schema file (reference/primitive_schemas.json).
seed:
  # Unity Y of the seed's table top: the three cubes of scenes/get_info_objects.json rest with their centres at
  # Y = 1.2850, 1.2725, 1.2600 and are 0.10, 0.075, 0.05 m cubes (their `scale`), so all three give 1.235.
  # The Feeding snapshot's objects rest on the same height (strawberries at 1.2476, the Kinova base at 1.181 in
  # both scenes).
  table_top_y: 1.235
  # The user's mouth point the seed's feeding programs move to (move_to_position x=-1.02, y=1.60, z=-0.07 in
  # its released runs); it is our mouth, whatever our scene's scale and person placement.
  mouth: [-1.02, 1.60, -0.07]
  # An absolute target within this distance (seed metres) of the mouth point is read as "at the mouth".
  mouth_radius: 0.05
  # The seed's Unity axes: X right (as the user sees it), Y up, Z forward (away from the user, whose camera is
  # at Z = -1.5 looking +Z). Ours: x right, y away from the user, z up. So (X, Y, Z) -> (x, z, y).
# Runs behind the paper's Table 1: the newest five run files of each folder (see bench/reference.py).
systems:
  coder: none
  coder+eval: eval
