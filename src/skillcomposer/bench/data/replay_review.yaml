# Hand review of seed programs that ran to their end here (every call succeeded) and still failed their
# prompt's check: is the seed's program wrong for its prompt, or is the check (or our scene) questionable?
# Read by bench/replay_report.py; it applies only to an episode whose program ran to its end, so a program
# that fails earlier (a slip, a refused placement) is reported by that cause instead.
# Runs are 1-5 in the order of the seed's files (oldest first); `all` means every run. Reviewed on the replay at
# commit 820be65, the Coder + Eval list completed on the replay at ca6efb2 (the programs are the seed's and do
# not change; what the body makes of them may). A hand-over attempt (a release at the mouth) that ran to its end
# takes its review too.
# verdict: seed = the seed's program is wrong for its prompt; check = the check or the scene is questionable;
# body = the program is right but what it released did not stay where it was set (reported as "release misplaced").
coder:  # none_objects, none_feeding: mostly one or two calls, the first steps of a longer task
  6: [{runs: all, verdict: seed, why: "only grasps the crackers; never carries them across or sets them down"}]
  7: [{runs: [1, 2, 4, 5], verdict: seed, why: "only grasps the rightmost banana; it is not moved or set down"}]
  8:
    - {runs: [2, 4], verdict: seed, why: "only grasps the orange"}
    - {runs: [1], verdict: seed, why: "moves the orange right and away from the user twice and never releases it"}
  10: [{runs: all, verdict: seed, why: "only grasps the orange"}]
  11: [{runs: all, verdict: seed, why: "only grasps the leftmost banana"}]
  12: [{runs: all, verdict: seed, why: "only grasps the apple; nothing is thrown"}]
  13: [{runs: [1, 4], verdict: seed, why: "only grasps the sphere; no move, no release"}]
  14: [{runs: all, verdict: seed, why: "moves to the smallest cube only, never to the largest"}]
  15: [{runs: all, verdict: seed, why: "makes one of the four moves"}]
  16: [{runs: all, verdict: seed, why: "grasps one object; nothing leaves the table"}]
  17: [{runs: all, verdict: seed, why: "grasps one cube; nothing leaves the table"}]
  18: [{runs: all, verdict: seed, why: "calls get_info only; nothing is sorted"}]
  19: [{runs: all, verdict: seed, why: "grasps one cube (or calls get_info); nothing is stacked"}]
  20: [{runs: all, verdict: seed, why: "grasps one object (run 2: grasps the same banana twice)"}]
  21: [{runs: all, verdict: seed, why: "grasps a strawberry (run 4: moves over one) and stops; nothing reaches the user"}]
  22: [{runs: all, verdict: seed, why: "grasps the cup and stops at the table; it is not brought to the user"}]
  23: [{runs: all, verdict: seed, why: "grasps (run 4: moves over) the knife and stops; it is not moved away"}]
  24: [{runs: all, verdict: seed, why: "grasps the peach (run 1: and holds it over the plate) but never releases it"}]
  25: [{runs: all, verdict: seed, why: "grasps the fork and stops; it is not brought to the mouth"}]
  26: [{runs: all, verdict: seed, why: "grasps the spoon and stops; it is not handed over"}]
  27: [{runs: all, verdict: seed, why: "grasps the fork and stops; nothing is swapped"}]
  28: [{runs: all, verdict: seed, why: "grasps the cup and stops"}]
  29: [{runs: all, verdict: seed, why: "grasps the strawberry and stops; it is not fed"}]
  30: [{runs: all, verdict: seed, why: "grasps the banana (run 4: holds it over the plate) but never releases it"}]
  31: [{runs: all, verdict: seed, why: "grasps one strawberry and stops"}]
  32: [{runs: all, verdict: seed, why: "grasps the peach and stops; no plate, no knife"}]
  34: [{runs: all, verdict: seed, why: "grasps a bread slice and stops"}]
  35: [{runs: all, verdict: seed, why: "grasps the napkin and stops; it never reaches the mouth"}]
  36: [{runs: all, verdict: seed, why: "grasps the banana (run 1: brings it to the mouth) and stops; the rest is not fed"}]
  37:
    - {runs: [1, 2, 3, 5], verdict: seed, why: "grasps the banana and stops"}
    - {runs: [4], verdict: seed, why: "the peach is carried over the plate but never released"}
  38:
    - {runs: [2, 3, 4, 5], verdict: seed, why: "grasps a bread slice (run 4: twice) and stops"}
    - {runs: [1], verdict: seed, why: "the strawberry is carried over the plate but never released (and the bread, dropped from above the plate, did not stay on it)"}
  39: [{runs: all, verdict: seed, why: "grasps the peach and stops"}]
  40: [{runs: all, verdict: seed, why: "grasps one fruit and stops; nothing is put on the plate"}]
coder+eval:  # eval_objects, eval_feeding
  6:
    - {runs: [1, 3, 4, 5], verdict: seed, stopped: true, why: "carries the crackers 0.5-0.6 m along +Z, from Z -0.335 to Z 0.165-0.265, past the table's far edge in the seed's own layout: the seed's Kinova stands at Z 0.084 with its base 5.4 cm below the table top (get_info_objects.json), so it stands beyond that edge, not on the table; ours is at the same place (y 0.30, Z 0.07), and the crackers fall behind the table here as they would there (or, where the release is a gentle one, cannot be lowered to the floor there and stay in the hand)"}
    - {runs: [2], verdict: seed, stopped: true, why: "carries the crackers 0.8 m to the right, from the layout's right end (X -0.611, the right-most object) away from the table's other side, and off the table"}
  11:
    - {runs: [4], verdict: seed, why: "moves the rightmost banana (Banana1) 10 cm right and the leftmost 5 cm left: the two are swapped"}
    - {runs: [1, 2, 3, 5], verdict: body, why: "moves each banana as asked, but lets Banana1 go 36 cm above the table (grasped with lift_height 0.3, released with a lift): the curved banana lands and rolls about 4 cm back, so it ends 1 cm from where it was instead of 5 (dropped from that height after a fresh grasp it lands 4 cm off with the held object's hand contacts on or off alike)"}
  8: [{runs: all, verdict: seed, why: "moves the fruit 15 cm along +Z, away from the user (the user's camera is at Z = -1.5 in the seed's scene as well), not closer"}]
  10: [{runs: all, verdict: check, why: "the program sets the orange at the seed's table centre (X -1.19, Z -0.43), which is our origin; the check measures from our table's centre, which lies off the origin wherever our table is not centred on it (at 820be65 it was 12 cm farther from the user, the table reaching back under the robot's base)"}]
  17:
    - {runs: [3], verdict: seed, why: "removes the crackers (food) too, and moves each item only 18 cm toward the user, which leaves it on our table"}
    - {runs: [1, 2, 4, 5], verdict: seed, stopped: true, why: "carries each lifted object 0.4-0.5 m (seed units) toward the user, to a point 1.18-1.34 m from the seed's own Kinova base (its reach is 0.90 m): it could not have run in the seed's scene either; here the point lies past the table's near edge and its drop strip, where our arm's reach ends too"}
  19: [{runs: [1], verdict: body, why: "stacks the cubes in a sensible place but drops the large cube from 5 cm onto the middle one (the seed's release drops by default); it falls off"}]
  35: [{runs: all, verdict: check, why: "our frame map sends the seed's mouth point to move_to_object('mouth'), the serving point 9 cm in front of the lips (so that food and utensils are handed over, never pushed into the face), and the seed's 2-3 cm strokes there keep the napkin 7-9 cm from the lips, never within the 2 cm a wipe needs. Mapping the point to the lips instead was tried and measured: at a standoff that keeps what the hand holds off the face (its reach from the grasp point, 1 cm for where a grasp closes, 1 cm gap) the napkin stops 2.2 cm from the lips, still outside the 2 cm; with 1 cm less, runs 2 and 5 wipe, but a banana re-grasped from the plate touched the face in the dry run and 39 runs 2, 4, 5 were refused. The check's reading of wiping is right; our planner's wipe adds the approach move the seed's program lacks"}]
  12:
    - {runs: [2, 4], verdict: seed, stopped: true, why: "lowers the held apple 0.8-1.0 m (seed units) straight down (run 2 also 0.3 m away from the user), still over the table: it aims 18-30 cm into the table top; the ground is past the table's edge, which the program never moves to (a real arm stops on the table top)"}
    - {runs: [5], verdict: seed, why: "moves the apple 0.3 m right and 0.4 m up and releases it: it falls back onto the table (X -0.64, inside the seed's own layout, whose objects reach X -0.61), not to the ground"}
  16:
    - {runs: [1], verdict: seed, stopped: true, why: "carries each lifted object 0.5 m (seed units) toward the user, to a point 1.18-1.34 m from the seed's own Kinova base (its reach is 0.90 m): it could not have run in the seed's scene either; here the point lies past the table's near edge and its drop strip, where our arm's reach ends too"}
    - {runs: [2, 4], verdict: seed, why: "moves every object 0.5 m right (+X) and drops it; the layout spans 1.16 m in X, so every object that starts more than 0.5 m from its right end (X < -1.11: Banana2, Orange, Can, Sphere, Banana1, Cube1) ends inside the bounding box of the objects' start positions, so on any rectangular table that held them: nothing is cleared from those"}
    - {runs: [3], verdict: seed, stopped: true, why: "moves every object 0.3 m toward the user (-Z) and 0.2 m up, then drops it; the layout spans 0.31 m in Z, so Banana1 (Z -0.269) ends at Z -0.569, inside the bounding box of the objects' start positions, so on any rectangular table that held them"}
    - {runs: [5], verdict: seed, why: "moves every object 0.3 m away from the user (+Z, toward the robot) and drops it; the sphere (Z -0.577) ends at Z -0.277, inside the bounding box of the objects' start positions, so on any rectangular table that held them"}
  20:
    - {runs: [1], verdict: seed, stopped: true, why: "sets the orange, the apple, both bananas and the crackers in a row at Z -0.45 but leaves the red cube (warm-coloured) where it is, 11 cm past the row's end; Banana2's place in the row is where the sphere stands, so its placement is refused 7 cm inside the sphere"}
    - {runs: [2, 3], verdict: seed, why: "moves each warm object right by a growing offset from its own place (run 2: 0 to 0.32 m, run 3: 0.30 to 0.46 m), which scatters them instead of bringing them together (run 3 pushes the crackers off the table's right end); the red cube is never moved"}
  27:
    - {runs: [2, 3], verdict: seed, why: "moves the fork onto the knife's place, then the knife to where the fork is now (the knife's own place): the two are not swapped"}
    - {runs: [4], verdict: seed, why: "sets the knife down at the fork's place while the fork still lies there (the knife lands on it), then carries the fork, with the knife on it, to the knife's place: both end at the knife's old place"}
  29:
    - {runs: [3], verdict: seed, why: "feeds Strawberry1, but the strawberry closest to the ham is Strawberry3 (the seed's snapshot: 11.4 cm from the ham, Strawberry2 14.2 cm, Strawberry1 15.4 cm)"}
  32:
    - {runs: [3], verdict: seed, why: "holds the knife 0.2 m (seed units) above the plate's centre, 4.5 cm over the peach here, and moves it sideways there: the knife never reaches the peach"}
    - {runs: [5], verdict: seed, why: "brings the knife 0.15 m (seed units) above the peach and stops: no cut, the knife never reaches it"}
