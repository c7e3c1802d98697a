# The grasp benchmark's matrix (benchmarks/grasp_bench.py). Lift heights run from 0 to the schema's maximum
# (program/primitives.json); durations from very short (the planner stretches it to the joint speed limit) past
# the default to a slow move.
lift_heights: [0.0, 0.15, 0.3, 0.5]
durations: {short: 0.2, default: null, long: 8.0}   # null: the schema's default
carry_inset: 0.03          # carry targets this far inside the scene's workspace box
carry_clearance: 0.04      # the carried object's bottom at least this far above the table top
start_seeds: [0, 1, 2, 3, 4]   # layouts (seed 0 the reference, others jittered) for grasps from start poses
placed_per_object: 20
placement_clearance: 0.015     # a table spot keeps this gap to other objects' footprints
settle_seconds: 1.0            # hold still at the end of a carry: the object must still be in the hand
table_inset: 0.05              # table spots at least this far inside the table's edges
spot_tries: 12                 # unreachable table spots tried before a placement counts as not placed
