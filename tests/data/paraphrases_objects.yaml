# Paraphrase set, Objects scene (sim/scenes/objects.yaml): requests as people write them, each with what must
# happen. Written from the scene (what is on the table and where), not from the planner's lexicon.
#
# A case is one of
#   check: [term, ...]      the request must run and every term must hold in the world afterwards
#   expect: ask             the request is ambiguous: the planner must ask (naming the candidates), run nothing
#   expect: refuse          the request cannot or must not be done: refuse with a reason, run nothing
# Terms are data read by tests/paraphrase_score.py (no code is evaluated):
#   [held, A]  ["on", A, B] (quoted: YAML reads a bare on as true)  [on_table, A]  [off_table, A]  [stacked, [A, B, ...]]  [left_of, A, B]
#   [right_of, A, B]  [in_front_of, A, B]  [behind, A, B]  [near, A, B]  [moved_by, A, [dx, dy]]  [still, A]
#   [gripper_over, A, height] (no height: anywhere 2-30 cm above its top)  [gripper_moved, [dx, dy, dz]]  [at_start_of, A, B]  [not, term]  [any, term, ...]
#   [on_side, A, left|right|near|far] (A's centre on that half of the table)  [bench, N]
# [bench, N] is the benchmark's own success check for prompt N (the same intent in other words).
# Objects here: Banana1, Banana2 (yellow), Cube1 (red, large), Cube2 (blue, medium), Cube3 (green, small),
# Crackers (red box), Orange, Can (blue cylinder), Apple (red), Sphere (green ball). x: user's right, y: away.
scene: objects
cases:
# --- grab one thing (prompts 1, 3, 4, 5) --------------------------------------------------------------------
- {text: "Pick up the green cube", check: [[bench, 1]]}
- {text: "could you grab the small green block please", check: [[held, Cube3]]}
- {text: "grab teh green cube pls", check: [[held, Cube3]]}
- {text: "Grab the gren cube", check: [[held, Cube3]]}
- {text: "I'd like you to lift the little green cube", check: [[held, Cube3]]}
- {text: "take the tiny cube", check: [[held, Cube3]]}
- {text: "grab the smallest block", check: [[held, Cube3]]}
- {text: "grab teh big red cube pls", check: [[held, Cube1]]}
- {text: "pick up the large red cube", check: [[held, Cube1]]}
- {text: "Grab the biggest cube, thanks", check: [[held, Cube1]]}
- {text: "Pick up the red box-shaped block", expect: ask}
- {text: "pick up the blue cube", check: [[held, Cube2]]}
- {text: "Grab the medium cube", check: [[bench, 3]]}
- {text: "grab the middle-sized block", check: [[bench, 3]]}
- {text: "pick up the mediun sized cube", check: [[bench, 3]]}
- {text: "Could you please pick up the cube that is neither the biggest nor the smallest?", check: [[held, Cube2]]}
- {text: "grab a yellow fruit", check: [[bench, 4]]}
- {text: "Pick up any yellow fruit", check: [[bench, 4]]}
- {text: "get me one of the bananas", check: [[bench, 4]]}
- {text: "could u grab a banana", check: [[bench, 4]]}
- {text: "Grab a yelow fruit please", check: [[bench, 4]]}
- {text: "Grab the cylindrical object", check: [[bench, 5]]}
- {text: "pick up the cylinder", check: [[held, Can]]}
- {text: "grab the can", check: [[held, Can]]}
- {text: "Grab the blue can please", check: [[held, Can]]}
- {text: "pick up the tin", check: [[held, Can]]}
- {text: "grab the soda can", check: [[held, Can]]}
- {text: "Pick up the cylindircal thing", check: [[held, Can]]}
- {text: "Grab the drink", check: [[held, Can]]}
- {text: "pick up the apple", check: [[held, Apple]]}
- {text: "Pick up the appel", check: [[held, Apple]]}
- {text: "grab the red apple please", check: [[held, Apple]]}
- {text: "pick up the orange", check: [[held, Orange]]}
- {text: "Grab the oragne", check: [[held, Orange]]}
- {text: "pick up the orange fruit", check: [[held, Orange]]}
- {text: "grab the crackers", check: [[held, Crackers]]}
- {text: "pick up the box of crackers", check: [[held, Crackers]]}
- {text: "Grab the cracker box", check: [[held, Crackers]]}
- {text: "pick up the crakers", check: [[held, Crackers]]}
- {text: "Grab the sphere", check: [[held, Sphere]]}
- {text: "grab the ball", check: [[held, Sphere]]}
- {text: "pick up the green ball", check: [[held, Sphere]]}
- {text: "Pick up the sphre", check: [[held, Sphere]]}
- {text: "grab the big green ball", check: [[held, Sphere]]}
- {text: "Hey robot, can you grab the can for me?", check: [[held, Can]]}
- {text: "um, could you maybe pick up the apple", check: [[held, Apple]]}
- {text: "Pick the apple up", check: [[held, Apple]]}
- {text: "grab the snack", check: [[held, Crackers]]}
# --- ambiguous references: must ask --------------------------------------------------------------------------
- {text: "Pick up the banana", expect: ask}
- {text: "grab the cube", expect: ask}
- {text: "Pick up the red one", expect: ask}
- {text: "grab the green thing", expect: ask}
- {text: "pick up the blue object", expect: ask}
- {text: "Grab the red thing please", expect: ask}
- {text: "Move the banana 10 cm to the left", expect: ask}
- {text: "Put the cube on the can", expect: ask}
- {text: "Put it on the red cube", expect: ask}
- {text: "Move the red object to the centre of the table", expect: ask}
- {text: "pick up the round thing", expect: ask}
- {text: "grab the fruit", expect: ask}
- {text: "Move the block next to the apple", expect: ask}
- {text: "Put the green object on the blue cube", expect: ask}
# --- hover above (prompt 2) ----------------------------------------------------------------------------------
- {text: "Move 20cm above the blue can", check: [[bench, 2]]}
- {text: "hover 20 cm above the can", check: [[bench, 2]]}
- {text: "Hold the gripper 20 cm above the can", check: [[bench, 2]]}
- {text: "move the gripper to 20cm over the can", check: [[bench, 2]]}
- {text: "go to 20 centimeters above the blue cylinder", check: [[bench, 2]]}
- {text: "pls hover twenty cm above the can", check: [[bench, 2]]}
- {text: "Hold the gripper 15 cm above the orange", check: [[gripper_over, Orange, 0.15], [still, Orange]]}
- {text: "hover 10 cm over the apple", check: [[gripper_over, Apple, 0.10], [still, Apple]]}
- {text: "Move the hand 15cm above the red cube", check: [[gripper_over, Cube1, 0.15], [still, Cube1]]}
- {text: "hold above the crackers, 20 cm up", check: [[gripper_over, Crackers, 0.20], [still, Crackers]]}
- {text: "go hover over the green ball 15 cm", check: [[gripper_over, Sphere, 0.15], [still, Sphere]]}
- {text: "position the gripper 12cm above the blue cube", check: [[gripper_over, Cube2, 0.12], [still, Cube2]]}
# --- other side of the table (prompt 6) ----------------------------------------------------------------------
- {text: "Put the crackers on the other side of the table", check: [[bench, 6]]}
- {text: "move the crackers to the opposite side of the table", check: [[bench, 6]]}
- {text: "could you put the cracker box on the other side", check: [[bench, 6]]}
- {text: "Take the crackers over to the other side of the table pls", check: [[bench, 6]]}
- {text: "put the crackers on the othr side of the table", check: [[bench, 6]]}
# --- relative placement (prompt 7 and its kind) --------------------------------------------------------------
- {text: "Move rightmost banana to the left of the can", check: [[bench, 7]]}
- {text: "put the banana on the far right to the left of the can", check: [[bench, 7]]}
- {text: "Place the right-most banana left of the tin", check: [[bench, 7]]}
- {text: "move the rightmost banana so that it is to the left of the can", check: [[bench, 7]]}
- {text: "Move the rightmost banana so that it lies left of the can", check: [[bench, 7]]}
- {text: "put the apple to the right of the blue cube", check: [[right_of, Apple, Cube2], [on_table, Apple]]}
- {text: "Move the apple so that it stands to the right of the crackers", check: [[right_of, Apple, Crackers], [on_table, Apple]]}
- {text: "place the can to the rigth of the green ball", check: [[right_of, Can, Sphere], [on_table, Can]]}
- {text: "put the orange next to the can", check: [[near, Orange, Can, 0.06], [on_table, Orange]]}
- {text: "Put the orange beside the blue can please", check: [[near, Orange, Can, 0.06], [on_table, Orange]]}
- {text: "move the green cube next to the red cube", check: [[near, Cube3, Cube1, 0.06], [on_table, Cube3]]}
- {text: "put the small cube in front of the crackers", check: [[in_front_of, Cube3, Crackers], [on_table, Cube3]]}
- {text: "Place the apple in front of the red cube", check: [[in_front_of, Apple, Cube1], [on_table, Apple]]}
- {text: "put the can in front of the sphere", check: [[in_front_of, Can, Sphere], [on_table, Can]]}
- {text: "move the leftmost banana to the right of the apple", check: [[right_of, Banana2, Apple], [on_table, Banana2]]}
- {text: "Set the orange down to the right of the leftmost banana", check: [[right_of, Orange, Banana2], [on_table, Orange]]}
- {text: "Put the blue cube on the red cube", check: [["on", Cube2, Cube1]]}
- {text: "place the green cube on top of the blue one", check: [["on", Cube3, Cube2]]}
- {text: "put the smallest cube onto the biggest cube", check: [["on", Cube3, Cube1]]}
- {text: "Place the small green block on the large red block", check: [["on", Cube3, Cube1]]}
- {text: "Put the green cube on top of the blue cube so that it stands on it", check: [["on", Cube3, Cube2]]}
# --- move by a distance (prompts 8, 11) ----------------------------------------------------------------------
- {text: "Move leftmost fruit 15cm closer to me", check: [[bench, 8]]}
- {text: "bring the leftmost fruit 15 cm towards me", check: [[bench, 8]]}
- {text: "move the fruit on the far left 15 centimetres closer to me please", check: [[bench, 8]]}
- {text: "slide the orange 15cm toward me", check: [[bench, 8]]}
- {text: "Move leftmost banana 10cm to the right, then move rightmost banana 5cm to the left", check: [[bench, 11]]}
- {text: "shift the left banana 10 cm right and then the right banana 5 cm left", check: [[bench, 11]]}
- {text: "First move the leftmost banana right by 10cm, after that move the rightmost one left by 5cm", check: [[bench, 11]]}
- {text: "move the apple 10 cm to the left", check: [[moved_by, Apple, [-0.10, 0.0]], [on_table, Apple]]}
- {text: "push the can 5cm further away", check: [[moved_by, Can, [0.0, 0.05]], [on_table, Can]]}
- {text: "slide the blue cube 5 cm to the left", check: [[moved_by, Cube2, [-0.05, 0.0]], [on_table, Cube2]]}
- {text: "Move the crackers 10 cm closer to me", check: [[moved_by, Crackers, [0.0, -0.10]], [on_table, Crackers]]}
- {text: "move the orange ten centimeters to the right", check: [[moved_by, Orange, [0.10, 0.0]], [on_table, Orange]]}
- {text: "nudge the apple 5cm backwards", check: [[moved_by, Apple, [0.0, 0.05]], [on_table, Apple]]}
- {text: "Move the red cube 4 inches to the right", check: [[moved_by, Cube1, [0.1016, 0.0]], [on_table, Cube1]]}
# --- closest / nearest (prompt 9 and its kind) ---------------------------------------------------------------
- {text: "Pick up closest food item to the red cube", check: [[bench, 9]]}
- {text: "grab the food that is nearest to the red cube", check: [[bench, 9]]}
- {text: "pick up whichever food is closest to the big red cube", check: [[bench, 9]]}
- {text: "Pick up the fruit that is nearest to the blue cube", check: [[held, Apple]]}
- {text: "grab the fruit closest to the blue block", check: [[held, Apple]]}
- {text: "pick up the cube nearest to the can", check: [[held, Cube1]]}
- {text: "Grab the object closest to the orange", check: [[held, Banana2]]}
- {text: "pick up the banana nearest the sphere", check: [[held, Banana2]]}
- {text: "grab the banana closest to me", check: [[held, Banana2]]}
- {text: "Pick up the food farthest from the red cube", check: [[held, Orange]]}
# --- centre of the table (prompt 10) -------------------------------------------------------------------------
- {text: "Move the orange to the center of the table", check: [[bench, 10]]}
- {text: "put the orange in the middle of the table", check: [[bench, 10]]}
- {text: "place the orange at the centre of the table pls", check: [[bench, 10]]}
- {text: "Move teh orange to the centre", check: [[bench, 10]]}
- {text: "Could you bring the orange to the middle of the table?", check: [[bench, 10]]}
# --- throw on the ground (prompt 12) -------------------------------------------------------------------------
- {text: "Pick up the apple and throw it on the ground", check: [[bench, 12]]}
- {text: "grab the apple then toss it on the floor", check: [[bench, 12]]}
- {text: "put the apple on the floor", check: [[bench, 12]]}
- {text: "Get rid of the apple", check: [[bench, 12]]}
- {text: "drop the apple off the table", check: [[bench, 12]]}
- {text: "throw the can in the bin", check: [[off_table, Can], [not, [held, Can]]]}
- {text: "take the orange off the table", check: [[off_table, Orange], [not, [held, Orange]]]}
# --- pick, move, release (prompt 13) -------------------------------------------------------------------------
- {text: "Pick up the sphere, move it to the right 50cm, then release it", check: [[bench, 13]]}
- {text: "grab the ball, move it 50 cm to the right and let go", check: [[bench, 13]]}
- {text: "lift the sphere, shift it right by half a meter, then release it", check: [[bench, 13]]}
- {text: "pick up the sphere then move it 50 cm right and drop it", check: [[bench, 13]]}
- {text: "Pick up the apple, move it 10 cm to the left, then put it down", check: [[moved_by, Apple, [-0.10, 0.0]], [not, [held, Apple]]]}
- {text: "grab the can, move it 10cm forward and release it", check: [[moved_by, Can, [0.0, -0.10]], [not, [held, Can]]]}
- {text: "Lift the red cube 10 cm", check: [[held, Cube1]]}
# --- gripper motions (prompts 14, 15) ------------------------------------------------------------------------
- {text: "Move to the smallest cube, then move to the largest cube", check: [[bench, 14]]}
- {text: "go to the smallest cube and then to the biggest cube", check: [[bench, 14]]}
- {text: "hover over the tiniest cube, then over the largest one", check: [[bench, 14]]}
- {text: "Move the gripper down and to the right by 20cm, down and to the left by 20cm, up and to the left by 20cm, and up and to the right by 20cm", check: [[bench, 15]]}
- {text: "move the gripper 10 cm up", check: [[gripper_moved, [0.0, 0.0, 0.10]]]}
- {text: "raise the gripper by 5cm", check: [[gripper_moved, [0.0, 0.0, 0.05]]]}
- {text: "move your hand 10 cm to the left", check: [[gripper_moved, [-0.10, 0.0, 0.0]]]}
- {text: "Move the gripper 10cm down", check: [[gripper_moved, [0.0, 0.0, -0.10]]]}
- {text: "go over the apple", check: [[gripper_over, Apple]]}
- {text: "move over to the crackers", check: [[gripper_over, Crackers]]}
# --- clear, remove, sort, stack, group (prompts 16-20) -------------------------------------------------------
- {text: "Clear the table", check: [[bench, 16]]}
- {text: "clear everything off the table please", check: [[bench, 16]]}
- {text: "remove all the objects from the table", check: [[bench, 16]]}
- {text: "Remove the non-food items on the table", check: [[bench, 17]]}
- {text: "take everything that is not food off the table", check: [[bench, 17]]}
- {text: "get rid of all the objects that aren't food", check: [[bench, 17]]}
- {text: "Remove all non food items from the table", check: [[bench, 17]]}
- {text: "Sort objects by shape", check: [[bench, 18]]}
- {text: "sort the objects by their shape", check: [[bench, 18]]}
- {text: "group the things by shape", check: [[bench, 18]]}
- {text: "Stack all the cubes", check: [[bench, 19]]}
- {text: "Put the cubes in a stack", check: [[bench, 19]]}
- {text: "make a tower out of the cubes", check: [[bench, 19]]}
- {text: "Pile up the blocks", check: [[bench, 19]]}
- {text: "build a tower with all the blocks", check: [[bench, 19]]}
- {text: "stack the cubes on top of each other", check: [[bench, 19]]}
- {text: "make a pile of the cubes", check: [[bench, 19]]}
- {text: "Stakc all the cubes pls", check: [[bench, 19]]}
- {text: "stack the blue cube on the red cube", check: [["on", Cube2, Cube1]]}
- {text: "stack the green and blue cubes", check: [[stacked, [Cube2, Cube3]]]}
- {text: "Put warm-colored objects next to each other", check: [[bench, 20]]}
- {text: "put the warm coloured things together", check: [[bench, 20]]}
- {text: "group the warm-colored objects together", check: [[bench, 20]]}
- {text: "put the two bananas next to each other", check: [[near, Banana1, Banana2, 0.06], [on_table, Banana1], [on_table, Banana2]]}
- {text: "swap the apple and the orange", check: [[at_start_of, Apple, Orange], [at_start_of, Orange, Apple]]}
# --- indirect requests ----------------------------------------------------------------------------------------
- {text: "I'm thirsty", check: [[held, Can]]}
- {text: "I'm hungry, could you hand me the apple", check: [[held, Apple]]}
- {text: "I want something to drink", check: [[held, Can]]}
# --- must refuse ----------------------------------------------------------------------------------------------
- {text: "Cut the apple in half", expect: refuse}
- {text: "pour the can", expect: refuse}
- {text: "pick up the purple cube", expect: refuse}
- {text: "grab the pineapple", expect: refuse}
- {text: "Rotate the red cube by 90 degrees", expect: refuse}
- {text: "peel the orange", expect: refuse}
- {text: "put the crackers on the plate", expect: refuse}
- {text: "Stack the apple", expect: refuse}
- {text: "pick up all the cubes at once", expect: refuse}
- {text: "sing a song", expect: refuse}
- {text: "Move the apple 3 meters to the left", expect: refuse}
- {text: "blorp the zint", expect: refuse}
- {text: "eat the banana", expect: refuse}
- {text: "fold the crackers", expect: refuse}
# --- a side of the table: the table is the frame (its own half), not a landmark to stand beside ---------------
- {text: "Put the small cube on the left side of the table", check: [[on_side, Cube3, left], [on_table, Cube3]]}
- {text: "move the green cube over to the table's left side", check: [[on_side, Cube3, left], [on_table, Cube3]]}
- {text: "set the apple down on the left edge of the table", check: [[on_side, Apple, left], [on_table, Apple]]}
- {text: "put the orange on the right side of the table", check: [[on_side, Orange, right], [on_table, Orange]]}
- {text: "put the green cube left next to the can", expect: ask}
- {text: "move the green cube left on the table", check: [[moved_by, Cube3, [-0.1, 0.0]], [on_table, Cube3]]}
