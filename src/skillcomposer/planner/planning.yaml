# Numbers the offline planner uses to turn words into coordinates (metres). Data, not code, so they can be tuned
# against the simulator without touching the planner.
clearance: 0.02          # gap left between the footprints of two objects placed next to each other
surface_margin: 0.015    # a thing set on a plate or tray keeps its footprint this far inside the rim
edge_margin: 0.03        # keep this far inside the table's edge
drop_clearance: 0.06     # carried object's bottom this far above the surface it is released onto
serve_gap: 0.03          # a served item's near edge this far from the mouth point: the simulator's "mouth" target
                         # stops at get_info's person.serve_point in front of the lips, the planner reaches on
sharp_serve_gap: 0.045   # the same for a thing the scene marks sharp (a fork: held 9 mm from the lips at 3 cm)
set_down_tolerance: 0.04  # a thing released this far (horizontally) from where it was set down did not stay: the
                          # summary says so instead of "done"
default_step: 0.10       # "move it left" with no distance given
off_table_margin: 0.12   # how far beyond the table edge things are put when removed from the table
search_step: 0.02        # grid step of the free-spot search
search_radius: 0.6       # give up looking for a free spot farther than this from the preferred point
next_to_gap: 0.10        # "next to X": the footprints at most this far apart, about a hand's width (nothing fits
                         # between)
beside_gap: 0.15         # "left of / right of / in front of / behind X": at most this far, X's neighbourhood on a
                         # table (a place setting keeps glass and cutlery within about 15 cm of the plate's rim).
                         # Farther it is no longer "left of X" but somewhere else on the table: the planner says
                         # it can't, naming what stands there
beside_angle: 40         # ... and X-to-it at most this many degrees off that direction (past 45 it is more
                         # "in front of" than "left of"), or within X's own extent across
wipe_stroke: 0.03        # side-to-side amplitude when wiping
wipe_gap: 0.01           # a wiping cloth's near edge this far from the mouth point (the lips): close, not touching
wipe_strokes: 2
gripper_floor: 0.03      # the gripper may not go lower than this above the table (plus half what it holds)
operator_distance: 0.35  # where "me" stands when the scene has no person: this far in front of the table's near edge
travel_height: 0.12      # carry things at least this high over the table top (release lowers them)
carry_duration: 4.0      # seconds for every move while holding something: the default 2 s shakes things loose, and
                         # one fixed value keeps programs alike so learned macros fit them
