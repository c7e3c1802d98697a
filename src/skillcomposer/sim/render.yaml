# Camera-stream numbers (sim/render.py, sim/meshlod.py, sim/detail.py, ui/streamer.py). Each was measured with
# benchmarks/render_fps.py on the 2-core llvmpipe machine; the reasons are next to the code that reads them.

# "reduced" detail: visual-mesh vertices merged on a grid this many metres apart. 4 mm is about 1.4 pixels at
# the robot in the 640x480 front view; it halves the Panda's triangles with no pixel clearly different.
reduced_cell_m: 0.004
# "coarse" detail, the step before collision shapes: the same clustering on an 8 mm grid. A fifth of the
# Panda's triangles (24k of 134k); 0.07% of pixels clearly unlike full (3.95% for collision shapes) at 10.6 ms
# of CPU a frame against 15.2 (reduced) and 8.1 (fast), measured side by side at load 16 (2 cores).
coarse_cell_m: 0.008
# Planes are drawn as a lighting grid of quads this far apart at the least (the scene floor asks for 5 cm).
plane_grid_m: 0.1
# auto detail: frames looked at before a decision, the part of the period a level above must be predicted to
# take before stepping back up, and the least time a level is held before stepping up.
auto_window: 10
up_margin: 0.7
hold_s: 5.0
# A step up that had to be taken back within its hold doubles the next hold, up to this: at load 7-10 on the
# shared 2-core machine the ladder went full/reduced/coarse/fast and back within one 19 s run. Each switch costs
# a re-upload of the visual meshes (5-120 ms of CPU, sim/render.py set_detail) and a window of frames drawn at
# the wrong level before the ladder can tell.
max_hold_s: 40.0
# The stream (ui/streamer.py) draws a change at the next slot of its 1/fps frame grid and sleeps until that slot
# after each frame. When a slot opens with nothing new, it looks for a change this often while the world may still
# be moving (a lock and a comparison of the joint positions: microseconds), so a late change is drawn within 4 ms;
# a world that has been still for two periods is looked at once a period until it moves.
poll_s: 0.004
