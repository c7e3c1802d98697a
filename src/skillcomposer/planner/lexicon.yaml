# The offline planner's vocabulary. Everything the planner understands about English is here, not in code.
# Multi-word phrases are matched longest first after lower-casing; keys are the canonical values the code uses.

# Verb classes. A clause's first verb decides its intent together with its arguments
# (e.g. "put X to the user's mouth" becomes a hand-over because of the destination).
verbs:
  pick: [pick up, pick, grab, grasp, take, lift, lift up, get, hold, seize, collect up, snatch]
  place: [put, place, set, lay, position, leave, collect, gather, bring back, return, transfer, deposit, drop "off", load]
  move: [move, shift, slide, push, nudge, carry, relocate, bring, take, keep]
  goto: [go, head, approach, hover, travel, reach]
  release: [release, let go, let go of, put down, set down, open, ungrasp, unhand]
  drop: [drop, throw, toss, dump, chuck]
  feed: [feed, give, hand, offer, serve, pass, deliver]
  stack: [stack, pile, pile up, stack up, tower]
  swap: [swap, switch, exchange, interchange, trade]
  sort: [sort, arrange, line up, order, organize, organise, group, line, align, rearrange]
  clear: [clear, remove, clean up, tidy, tidy up, get rid of, discard, take away, clean "off", empty]
  wipe: [wipe, dab, clean]
  make: [make, assemble, prepare, build, compose, create, fix]

# Verbs the robot has no skill for; a clause with one is refused with this reason.
unsupported_verbs:
  cut: "cut things (it has no cutting skill; it can only move, grasp and release objects)"
  slice: "slice things (it has no cutting skill; it can only move, grasp and release objects)"
  chop: "chop things (it has no cutting skill; it can only move, grasp and release objects)"
  pour: "pour (it cannot tilt what it holds)"
  cook: "cook"
  heat: "heat things"
  wash: "wash things"
  eat: "eat"
  drink: "drink"
  peel: "peel things"
  spread: "spread things"
  stir: "stir"
  fold: "fold things"
  rotate: "rotate objects (the primitives keep the gripper pointing down)"
  turn: "turn objects (the primitives keep the gripper pointing down)"
  flip: "flip objects"
  shake: "shake things"
  close: "close the gripper on nothing"
  use: "use a tool"

# Inflected forms to their lemma, for verbs and nouns whose plural/-ing form is irregular.
lemmas:
  putting: put
  placing: place
  picking: pick
  grabbing: grab
  taking: take
  moving: move
  stacking: stack
  swapping: swap
  sorting: sort
  feeding: feed
  giving: give
  handing: hand
  bringing: bring
  dropping: drop
  throwing: throw
  setting: set
  lifting: lift
  arranging: arrange
  lining: line
  removing: remove
  clearing: clear
  wiping: wipe
  cutting: cut
  using: use
  strawberries: strawberry
  cherries: cherry
  berries: berry
  knives: knife
  glasses: glass
  peaches: peach
  sandwiches: sandwich
  boxes: box
  loaves: bread
  people: person
  dishes: dish
  items: item
  things: thing
  objects: object
  ones: one
  spheres: sphere
  cubes: cube
  blocks: block
  cups: cup
  mugs: mug
  cans: can
  bananas: banana
  apples: apple
  oranges: orange
  forks: fork
  spoons: spoon
  plates: plate
  utensils: utensil
  fruits: fruit
  toys: toy
  drinks: drink
  napkins: napkin
  crackers: crackers
  breads: bread
  hams: ham
  foods: food
  cylinders: cylinder
  balls: ball
  shapes: shape
  colors: color
  colours: color
  sizes: size

# Words that carry no meaning for the planner.
stopwords: [please, robot, can, you, could, would, kindly, now, just, also, too, of, "'s", your, there, again,
  ahead, is, are, be, which, what, let, carefully, gently, slowly, quickly, sure, ok, okay, so, that, this,
  will, want, need, i, like, to, for, go, please do, currently, located, lying, sitting, placed, which is,
  that is, that are, who, thanks, thank, time, also, its, their, from, in, at, with, the, way, as, well, shall,
  straight, directly, exactly, about, around, approximately, roughly, some, up, from there, there, here, do]

determiners:
  definite: [the, this, that, these, those, his, their, my, your]  # a possessive picks one thing as "the" does
  indefinite: [a, an, any, some, one]
  universal: [all, every, each, both, all of the, all the, every single]

# The rest of the sentence tells the planner where things go. Keys are canonical relation names.
relations:
  "on": [on top of, "on", onto, upon, atop, on to, in, into, inside]
  left_of: [to the left of, left of, on the left of, on the left side of, to the left side of]
  right_of: [to the right of, right of, on the right of, on the right side of, to the right side of]
  in_front_of: [in front of, before, closer to me than, nearer to me than, in front]
  behind: [behind, in back of, at the back of, farther than, beyond]
  next_to: [next to, beside, besides, by, near, close to, alongside, adjacent to, nearby, by the side of, together with]
  between: [between, in between]
  above: [above, over, on top]
  away_from: [away from, far from, far away from, out of reach of, away, further away from, farther away from,
    further from, farther from]
  to: [to, toward, towards, up to, at]
  from: [from, "off", off of, out of]

# Places that are not objects. Keys are canonical.
places:
  user: [user, the user, human, person, me, patient, them, him, her, he, she, care recipient, recipient, mouth, face, lips,
    user's mouth, person's mouth, human's mouth, their mouth, his mouth, her mouth, my mouth, the user's mouth]
  table_center: [center of the table, centre of the table, middle of the table, table center, table centre,
    center, centre, middle]
  other_side: [other side of the table, opposite side of the table, other side, opposite side, other end of the table]
  ground: [ground, floor, the ground, the floor, off the table, bin, trash, rubbish]
  table_side: [side of the table, side, edge of the table, edge, corner, aside, out of the way]
  table: [table, the table, tabletop, table top]

# Directions for relative motion. Vectors are unit steps in the world frame (x right, y away, z up).
directions:
  left: {words: [left, leftward, leftwards, to the left, towards the left, toward the left], vector: [-1, 0, 0]}
  right: {words: [right, rightward, rightwards, to the right, towards the right, toward the right], vector: [1, 0, 0]}
  toward_user: {words: [closer to me, nearer to me, toward me, towards me, closer, nearer, forward, forwards,
    toward the user, towards the user, to the front, front, closer to the user, nearer the user], vector: [0, -1, 0]}
  away_user: {words: [farther from me, further from me, away from me, farther, further, backward, backwards,
    back, to the back, farther away, further away], vector: [0, 1, 0]}
  up: {words: [up, upward, upwards, higher, raise, up higher], vector: [0, 0, 1]}
  down: {words: [down, downward, downwards, lower, low], vector: [0, 0, -1]}

units:
  m: {words: [m, meter, meters, metre, metres], scale: 1.0}
  cm: {words: [cm, centimeter, centimeters, centimetre, centimetres, cms], scale: 0.01}
  mm: {words: [mm, millimeter, millimeters, millimetre, millimetres], scale: 0.001}
  in: {words: [inch, inches, in, '"'], scale: 0.0254}
  ft: {words: [foot, feet, ft], scale: 0.3048}

numbers:
  zero: 0
  one: 1
  two: 2
  three: 3
  four: 4
  five: 5
  six: 6
  seven: 7
  eight: 8
  nine: 9
  ten: 10
  eleven: 11
  twelve: 12
  fifteen: 15
  twenty: 20
  thirty: 30
  forty: 40
  fifty: 50
  half: 0.5
  a couple of: 2
  couple of: 2
  pair of: 2

colors:
  red: [red, crimson, scarlet]
  green: [green]
  blue: [blue, navy]
  yellow: [yellow, golden]
  orange: [orange]
  white: [white]
  black: [black]
  brown: [brown, tan]
  pink: [pink]
  purple: [purple, violet]
  grey: [grey, gray, silver]

# Adjectives that stand for a set of colours.
color_groups:
  warm: [warm-colored, warm-coloured, warm colored, warm coloured, warm, warm-colour, warm-color]
  cool: [cool-colored, cool-coloured, cool colored, cool coloured, cool, cold-colored]
color_group_members:
  warm: [red, orange, yellow, pink, brown]
  cool: [blue, green, purple, grey]

# Words by which the speaker names themself. Where a person sits at the table, "closest to me" has two readings
# (the speaker at the near edge, as "toward me" means, or the person served across the table): asked when they differ.
speaker_words: [me, my, i, myself, us, we]

# Superlatives and ordering words: key -> how to rank the candidates.
superlatives:
  leftmost: [leftmost, left-most, farthest left, furthest left, most left, far left]
  rightmost: [rightmost, right-most, farthest right, furthest right, most right, far right]
  closest: [closest, nearest, nearest to me, closest to me, closest to the user, nearest to the user, front-most,
    frontmost]
  farthest: [farthest, furthest, farthest from me, furthest from me, farthest away, furthest away, back-most, backmost]
  largest: [largest, biggest, largest-sized, tallest, heaviest, bigger, larger]
  smallest: [smallest, littlest, tiniest, smaller, shortest]
  medium: [medium, medium-sized, medium sized, middle-sized, mid-sized, middle sized, midsized, mid-size, medium-size]
  highest: [highest, topmost, top]
  lowest: [lowest, bottom, bottommost]

# Gradable size adjectives; they use the scene's size_class when it has one.
sizes:
  large: [large, big, huge, giant, larger-sized]
  small: [small, little, tiny, mini]

# Ordinals pick by position left to right ("the second banana").
ordinals:
  first: 1
  second: 2
  third: 3
  fourth: 4
  last: -1

# Shape adjectives and shape nouns -> the shape names get_info reports.
shapes:
  cube: [cube, cubic, cuboid, block, box, boxy, square]
  sphere: [sphere, spherical, ball, round, globe, orb]
  cylinder: [cylinder, cylindrical, tube, tubular]
  flat: [flat, disc, disk]

# Categories. Members are object types (names without digits); the scene's own categories are used too.
categories:
  fruit: [banana, apple, orange, peach, strawberry, pear, grape, lemon, cherry, berry, plum, kiwi, mango]
  food: [banana, apple, orange, peach, strawberry, pear, grape, lemon, cherry, crackers, cracker, ham, bread,
    cheese, sandwich, cookie, snack, soup, meat, egg, carrot]
  utensil: [fork, spoon, knife, chopsticks, spatula]
  cutlery: [fork, spoon, knife]
  drink: [cup, glass, mug, bottle, can, juice, water]
  container: [cup, glass, mug, bowl, plate, can, bottle]
  sharp: [knife, scissors, fork]
  dangerous: [knife, scissors]
  toy: [cube, sphere, block, ball]
  tableware: [plate, cup, glass, mug, bowl, fork, spoon, knife, napkin]
  healthy: [banana, apple, orange, peach, strawberry, pear, grape, berry]
  meat: [ham, meat, bacon]

# Words naming a category (nouns and adjectives).
category_words:
  fruit: [fruit, fruity]
  food: [food, food item, foodstuff, edible, edibles, eatable, snack item, something to eat, anything to eat]
  utensil: [utensil, utensils, silverware, tool]
  cutlery: [cutlery]
  drink: [drink, beverage, something to drink, anything to drink, drinkable, container to drink from]
  container: [container]
  sharp: [sharp, pointy, pointed]
  dangerous: [dangerous, unsafe, hazardous, risky, harmful, dangerous item]
  toy: [toy]
  tableware: [tableware, dishware, dish]
  healthy: [healthy, nutritious, wholesome]
  meat: [meat]

# Nouns that match any graspable object ("the object", "everything").
generic_nouns: [object, item, thing, one, stuff, everything, something, anything, objects, items, things]

# Words that negate the next category or colour ("non-food items", "objects that are not red").
negations: [non, not, "no", non-, except, other than, but]

# Object nouns that are near-synonyms; used only when the scene has nothing with the word itself, and said so.
near_synonyms:
  glass: [cup, mug]
  cup: [glass, mug]
  mug: [cup, glass]
  can: [cylinder, tin]
  tin: [can]
  ball: [sphere]
  sphere: [ball]
  box: [cube, crackers]
  block: [cube]
  cracker: [crackers]
  crackers: [cracker]
  bread: [toast, slice]
  ham: [meat]
  cutlery: [fork, spoon, knife]
  plate: [dish, bowl]
  dish: [plate, bowl]
  bowl: [plate, dish]

# Properties one can sort or line up by.
sort_keys:
  shape: [shape, shapes, type, kind, category]
  color: [color, colour, colors, colours]
  size: [size, sizes, volume, height]
  x: [position, left to right, from left to right]

# The gripper itself, as a thing one can move.
gripper_words: [gripper, hand, end effector, end-effector, arm, claw, robot arm, fingers, yourself]

# Clause separators. "and" only separates clauses when a verb follows it.
clause_breaks: [and then, then, after that, afterwards, after this, next, finally, lastly, and finally,
  and after that, followed by, before that]
sequence_markers: [first, firstly, to start, to begin, initially, second, third, last]

# Dishes the planner can assemble on a surface, as layers bottom to top. "$filling" is the word before the dish.
dishes:
  sandwich: {layers: [bread, $filling, bread], default_filling: ham}
  snack: {items: [food]}
  meal: {items: [food]}

pronouns:
  singular: [it, this one, that one, the same one, the same object, that object, this object]
  plural: [them, they, those, these, both of them, all of them, all of those, the rest]

# Destinations that name the group itself ("put the red things next to each other").
together_words: [each other, one another, together, side by side, in a group, in a row, in a line, next to one another]

# "by" before a clause ("make a snack by placing ...") or a distance ("down by 20cm").
by_words: [by]
