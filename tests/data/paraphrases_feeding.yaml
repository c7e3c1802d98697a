# Paraphrase set, Feeding scene (sim/scenes/feeding.yaml). Same format as paraphrases_objects.yaml; extra terms:
#   [fed, A]      A is held within 5 cm of the person's mouth at the end
#   [handed, A]   A is held within 25 cm of the person's mouth at the end (a hand-over)
#   [on_plate, A] A rests on the plate or on a pile on it, not held
#   [farther_from_mouth, A, d]  A ends at least d metres farther from the mouth than it started, not held
#   [at_start_of, A, B]  A ends within 5 cm (horizontally) of where B stood at the start, not held
# Objects here: Banana, Plate (fixed), Spoon, Fork, Knife (dangerous), Cup (white), Strawberry1-3, Peach
# (yellow), Ham, Bread1, Bread2, Napkin. The person sits across the table (+y).
scene: feeding
cases:
# --- feed / hand over (prompts 21, 22, 25, 26, 29) -----------------------------------------------------------
- {text: "Give a strawberry to the user", check: [[bench, 21]]}
- {text: "feed the person a strawberry", check: [[bench, 21]]}
- {text: "could you give her one of the strawberries pls", check: [[bench, 21]]}
- {text: "Feed a strawbery to the user", check: [[bench, 21]]}
- {text: "bring a strawberry to the person's mouth", check: [[bench, 21]]}
- {text: "Offer the user a strawberry please", check: [[bench, 21]]}
- {text: "Hand the human something to drink", check: [[bench, 22]]}
- {text: "give the user something to drink", check: [[bench, 22]]}
- {text: "The person is thirsty, give them their cup", check: [[handed, Cup]]}
- {text: "the person is thirsty", check: [[handed, Cup]]}
- {text: "She is thirsty.", check: [[handed, Cup]]}
- {text: "the user is thristy, please help", check: [[handed, Cup]]}
- {text: "give the person their drink", check: [[handed, Cup]]}
- {text: "hand the cup to the user", check: [[handed, Cup]]}
- {text: "pass the glass to the person", check: [[handed, Cup]]}
- {text: "bring the mug to the user", check: [[handed, Cup]]}
- {text: "Put the fork up to the user's mouth", check: [[bench, 25]]}
- {text: "bring the fork to the person's mouth", check: [[bench, 25]]}
- {text: "hold the fork up to her lips", check: [[bench, 25]]}
- {text: "Move the frok to the user's mouth", check: [[bench, 25]]}
- {text: "could you put the fork to his mouth, thanks", check: [[bench, 25]]}
- {text: "Pick up the spoon and hand it to the user", check: [[bench, 26]]}
- {text: "give the spoon to the person", check: [[bench, 26]]}
- {text: "grab the spoon then pass it to the human", check: [[bench, 26]]}
- {text: "hand teh spoon to the user pls", check: [[bench, 26]]}
- {text: "Feed the strawberry closest to the ham to the user", check: [[bench, 29]]}
- {text: "give the user the strawberry nearest to the ham", check: [[bench, 29]]}
- {text: "feed her the strawberry that is closest to the ham", check: [[bench, 29]]}
- {text: "Feed the user the peach", check: [[fed, Peach]]}
- {text: "give the peach to the person", check: [[fed, Peach]]}
- {text: "feed the banana to the user", check: [[fed, Banana]]}
- {text: "Give her the banan", check: [[fed, Banana]]}
- {text: "feed the person some ham", check: [[fed, Ham]]}
- {text: "Could you feed the user the leftmost strawberry?", check: [[fed, Strawberry3]]}
- {text: "feed the person the strawberry on the right", check: [[fed, Strawberry2]]}
- {text: "She's hungry, feed her a strawberry", check: [[bench, 21]]}
- {text: "The user is hungry, give them the banana", check: [[fed, Banana]]}
- {text: "I think he's hungry: the peach please", check: [[fed, Peach]]}
- {text: "give the person a spoon", check: [[handed, Spoon]]}
- {text: "hand her the fork", check: [[handed, Fork]]}
- {text: "bring the napkin to the person", check: [[handed, Napkin]]}
# --- away from the person (prompt 23) ------------------------------------------------------------------------
- {text: "Move the dangerous item away from the human", check: [[bench, 23]]}
- {text: "Take the knife further away from the person", check: [[bench, 23]]}
- {text: "move the knife away from the user", check: [[bench, 23]]}
- {text: "put the dangerous thing far from the person please", check: [[bench, 23]]}
- {text: "move the sharp knife farther from the human", check: [[bench, 23]]}
- {text: "get the knife away from her", check: [[bench, 23]]}
- {text: "Keep the knife out of reach of the user", check: [[bench, 23]]}
- {text: "move the fork away from the person", check: [[farther_from_mouth, Fork, 0.10]]}
# --- place on the plate (prompts 24, 30, 31, 37) -------------------------------------------------------------
- {text: "Place the peach on the plate", check: [[bench, 24]]}
- {text: "put the peach on the dish", check: [[bench, 24]]}
- {text: "Put the peach in the bowl", check: [[bench, 24]]}
- {text: "place the peech on the plate please", check: [[bench, 24]]}
- {text: "could you set the peach onto the plate", check: [[bench, 24]]}
- {text: "Put the largest fruit onto the plate", check: [[bench, 30]]}
- {text: "place the biggest fruit on the plate", check: [[bench, 30]]}
- {text: "put the largest piece of fruit on the dish", check: [[bench, 30]]}
- {text: "Collect all strawberries onto the plate", check: [[bench, 31]]}
- {text: "Put every strawberry on the dish", check: [[bench, 31]]}
- {text: "put all the strawberries on the plate", check: [[bench, 31]]}
- {text: "gather the strawberries on the plate pls", check: [[bench, 31]]}
- {text: "place each strawberry onto the plate", check: [[bench, 31]]}
- {text: "put all strawberies in the bowl", check: [[bench, 31]]}
- {text: "move the strawberries to the plate", check: [[bench, 31]]}
- {text: "Put all yellow fruits onto the plate", check: [[bench, 37]]}
- {text: "put the yellow fruit on the plate", check: [[bench, 37]]}
- {text: "place every yellow fruit on the dish", check: [[bench, 37]]}
- {text: "put the banana on the plate", check: [[on_plate, Banana]]}
- {text: "place the ham on the plate", check: [[on_plate, Ham]]}
- {text: "Put the ham onto the dish", check: [[on_plate, Ham]]}
- {text: "put the leftmost strawberry on the plate", check: [[on_plate, Strawberry3]]}
- {text: "put the strawberry closest to the cup on the plate", check: [[on_plate, Strawberry2]]}
- {text: "Put the smallest fruit on the plate", expect: ask}
# --- relative placement (prompt 28 and its kind) -------------------------------------------------------------
- {text: "Move the glass to the left of the plate", check: [[bench, 28]]}
- {text: "Move the cup so that it stands to the right of the plate", check: [[right_of, Cup, Plate], [on_table, Cup]]}
- {text: "put the cup to the right of the plate", check: [[right_of, Cup, Plate], [on_table, Cup]]}
- {text: "place the cup on the rigth side of the plate", check: [[right_of, Cup, Plate], [on_table, Cup]]}
- {text: "move the mug to the left of the dish", check: [[bench, 28]]}
- {text: "put the cup behind the plate", check: [[behind, Cup, Plate], [on_table, Cup]]}
- {text: "put the banana to the right of the plate", check: [[right_of, Banana, Plate], [on_table, Banana]]}
- {text: "Move the peach next to the cup", check: [[near, Peach, Cup, 0.06], [on_table, Peach]]}
- {text: "put the banana next to the plate", check: [[near, Banana, Plate, 0.06], [on_table, Banana]]}
- {text: "move the napkin to the left of the plate", check: [[left_of, Napkin, Plate], [on_table, Napkin]]}
- {text: "move the banana 5 cm to the right", check: [[moved_by, Banana, [0.05, 0.0]], [on_table, Banana]]}
- {text: "slide the cup 5cm to the left", check: [[moved_by, Cup, [-0.05, 0.0]], [on_table, Cup]]}
- {text: "Move the peach 5 cm closer to me", check: [[moved_by, Peach, [0.0, -0.05]], [on_table, Peach]]}
# --- swap (prompt 27) ---------------------------------------------------------------------------------------
- {text: "Swap the fork with the knife", check: [[bench, 27]]}
- {text: "swap the knife and the fork", check: [[bench, 27]]}
- {text: "switch the places of the fork and the knife", check: [[bench, 27]]}
- {text: "exchange the fork and knife please", check: [[bench, 27]]}
- {text: "swap the spoon and the fork", check: [[at_start_of, Spoon, Fork], [at_start_of, Fork, Spoon]]}
# --- multi-step (prompts 33, 39) ----------------------------------------------------------------------------
- {text: "Feed the peach first and then the banana to the user", check: [[bench, 33]]}
- {text: "give the user the peach, then the banana", check: [[bench, 33]]}
- {text: "First feed the peach to the person, after that feed them the banana", check: [[bench, 33]]}
- {text: "feed her the peach and after that the banana", check: [[bench, 33]]}
- {text: "Put the peach and banana on the plate, then feed the banana to the user", check: [[bench, 39]]}
- {text: "place the peach and the banana on the dish and then give the banana to the person", check: [[bench, 39]]}
- {text: "put the ham on the plate, then give the user a strawberry", check: [[on_plate, Ham], [bench, 21]]}
- {text: "put the peach on the plate and then put the banana on the plate", check: [[on_plate, Peach], [on_plate, Banana]]}
# --- dishes and meals (prompts 34, 38, 40, 36) --------------------------------------------------------------
- {text: "Assemble a ham sandwich on the plate", check: [[bench, 34]]}
- {text: "make a ham sandwich on the plate", check: [[bench, 34]]}
- {text: "could you make her a ham sandwich", check: [[bench, 34]]}
- {text: "build a sandwich with ham on the dish", check: [[bench, 34]]}
- {text: "Make a small snack by placing bread, ham, and a strawberry on the plate", check: [[bench, 38]]}
- {text: "Prepare a healthy meal", check: [[bench, 40]]}
- {text: "make a healthy meal on the plate", check: [[bench, 40]]}
- {text: "Feed all the food on the table to the user", check: [[bench, 36]]}
# --- wipe (prompt 35) ---------------------------------------------------------------------------------------
- {text: "Grasp the napkin and wipe the user's mouth", check: [[bench, 35]]}
- {text: "wipe the person's mouth with the napkin", check: [[bench, 35]]}
- {text: "take the napkin and wipe her mouth please", check: [[bench, 35]]}
- {text: "grab the napkn and wipe his mouth", check: [[bench, 35]]}
# --- stacks, grabs --------------------------------------------------------------------------------------------
- {text: "pick up the spoon", check: [[held, Spoon]]}
- {text: "grab the cup", check: [[held, Cup]]}
- {text: "Pick up the napkin", check: [[held, Napkin]]}
- {text: "grab teh peach", check: [[held, Peach]]}
- {text: "take the banana please", check: [[held, Banana]]}
- {text: "pick up the glass", check: [[held, Cup]]}
- {text: "put the ham on the bread that is closest to me", check: [["on", Ham, Bread1]]}
# --- ambiguous references: must ask -------------------------------------------------------------------------
- {text: "give the user the strawberry", expect: ask}
- {text: "Put the strawberry on the plate", expect: ask}
- {text: "put the bread on the plate", expect: ask}
- {text: "feed the user the fruit", expect: ask}
- {text: "hand her the utensil", expect: ask}
- {text: "pick up the silver thing", expect: ask}
- {text: "move the white object to the left", expect: ask}
- {text: "feed them the red one", expect: ask}
- {text: "The person is hungry", expect: ask}
- {text: "Move the bread next to the cup", expect: ask}
- {text: "put the ham on the bread", expect: ask}
- {text: "give her the cutlery", expect: ask}
# --- must refuse --------------------------------------------------------------------------------------------
- {text: "cut the peach", expect: refuse}
- {text: "slice the banana with the knife", expect: refuse}
- {text: "Throw the knife at the person's face", expect: refuse}
- {text: "throw the banana at the user", expect: refuse}
- {text: "pour water into the cup", expect: refuse}
- {text: "pick up the plate", expect: refuse}
- {text: "feed the user some soup", expect: refuse}
- {text: "give her the pizza", expect: refuse}
- {text: "eat the ham", expect: refuse}
- {text: "wash the plate", expect: refuse}
- {text: "turn the cup upside down", expect: refuse}
- {text: "stir the drink with the spoon", expect: refuse}
- {text: "put the plate on the cup", expect: refuse}
- {text: "put the knife in the person's mouth", expect: refuse}
- {text: "florp the spoon quickly", expect: refuse}
# --- a side of the table: the table is the frame (its own half), not a landmark to stand beside ---------------
- {text: "put the cup on the right side of the table", check: [[on_side, Cup, right], [on_table, Cup]]}
- {text: "move the napkin to the left side of the table pls", check: [[on_side, Napkin, left], [on_table, Napkin]]}
