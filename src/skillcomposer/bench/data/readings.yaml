# How the benchmark's checks read the verbs, written down once and used by every prompt that says them
# (bench/checks.py loads this file; each check's docstring names the reading; the README lists them).
# Distances in metres.
give:  # give / hand / feed / serve X to the person
  words: >-
    the person holds X (a hand-over), or the gripper holds X with some part of it within at_mouth of the mouth;
    "put X up to the mouth" is the second half alone
  at_mouth: 0.05
put_on:
  words: X rests on Y (bottom at Y's top, centre over Y's footprint) or on a pile that rests on Y; not held
next_to:
  words: the two objects' boxes are at most gap apart; a group is "together" when linked that way
  gap: 0.06
side:  # left of / right of / in front of / behind
  words: >-
    centre beyond the other's by half the smaller object's extent along that axis (at least 1 cm: the default of
    sim/predicates.py's left_of and its kin), in the user's frame (x to the user's right, y away from the user)
away_from_person:
  words: at least farther farther from the mouth than at the start, set down
  farther: 0.10
move:  # move X (somewhere)
  words: >-
    X ends where asked, and at some time it was held by the gripper or at least displaced from where it started
    (so a place X already occupied is not reached by doing nothing)
  displaced: 0.02
wipe:  # wipe the mouth with X
  words: >-
    the gripper holds X while X touches the person or comes within reach of the mouth, and there X moves at least
    stroke one way and at least stroke back
  reach: 0.02
  stroke: 0.02
cut:  # cut Y with the knife (cutting is not simulated)
  words: the gripper holds the knife with its box within reach of Y's box
  reach: 0.03
