# Camera-stream numbers (sim/render.py, sim/meshlod.py, sim/detail.py). Each was measured with
# benchmarks/render_fps.py on the 2-core llvmpipe machine; the reasons are next to the code that reads them.

# "reduced" detail: visual-mesh vertices merged on a grid this many metres apart. 4 mm is about 1.4 pixels at
# the robot in the 640x480 front view; it halves the Panda's triangles with no pixel clearly different.
reduced_cell_m: 0.004
# Planes are drawn as a lighting grid of quads this far apart at the least (the scene floor asks for 5 cm).
plane_grid_m: 0.1
# auto detail: frames looked at before a decision, the part of the period a level above must be predicted to
# take before stepping back up, and the least time a level is held before stepping up.
auto_window: 10
up_margin: 0.7
hold_s: 5.0
