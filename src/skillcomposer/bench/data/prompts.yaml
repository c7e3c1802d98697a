# The 40 evaluation prompts of the SkillComposer paper, in order (1-20 Objects, 21-40 Feeding).
# Source: the paper's released data, github.com/jwoods7097/RCareWorld, folder rcg/ (prompt list from
# rcg/review_results.py at 7496dcaef6811d9a35d742b3c0d81a585b196493, categories from PROMPT_CATEGORIES in
# rcg/table.py at 23334926d7742809840a4798b92024a966586cba), as copied to ../shared/reference/prompts.json.
# `earlier_variant` is the wording used in the seed's runs before July 15 (read when matching their CSVs).
# Each category's `example` is the representative prompt the paper's Table 1 shows for it.
# The success check for each id is in bench/objects.py (1-20) and bench/feeding.py (21-40).

source: 'SkillComposer paper, released data: https://github.com/jwoods7097/RCareWorld (rcg/)'
categories:
- name: Object Manipulation
  env: objects
  example: Grab a yellow fruit
- name: Spatial Reasoning
  env: objects
  example: Move rightmost banana to the left of the can
- name: Multi-Step Actions
  env: objects
  example: Pick up the sphere, move it to the right 50cm, then release it
- name: Goal Planning
  env: objects
  example: Stack all the cubes
- name: Human-Robot Interaction
  env: feeding
  example: Put the fork up to the user's mouth
- name: Multi-Step Human-Robot Interaction
  env: feeding
  example: Feed the peach first and then the banana to the user
prompts:
- id: 1
  env: objects
  category: Object Manipulation
  prompt: Grab the green cube
- id: 2
  env: objects
  category: Object Manipulation
  prompt: Move 20cm above the blue can
- id: 3
  env: objects
  category: Object Manipulation
  prompt: Grab the medium-sized cube
- id: 4
  env: objects
  category: Object Manipulation
  prompt: Grab a yellow fruit
- id: 5
  env: objects
  category: Object Manipulation
  prompt: Grab the cylindrical object
- id: 6
  env: objects
  category: Spatial Reasoning
  prompt: Put the crackers on the other side of the table
- id: 7
  env: objects
  category: Spatial Reasoning
  prompt: Move rightmost banana to the left of the can
- id: 8
  env: objects
  category: Spatial Reasoning
  prompt: Move leftmost fruit 15cm closer to me
- id: 9
  env: objects
  category: Spatial Reasoning
  prompt: Pick up closest food item to the red cube
- id: 10
  env: objects
  category: Spatial Reasoning
  prompt: Move the orange to the center of the table
- id: 11
  env: objects
  category: Multi-Step Actions
  prompt: Move leftmost banana 10cm to the right, then move rightmost banana 5cm to the left
- id: 12
  env: objects
  category: Multi-Step Actions
  prompt: Pick up the apple and throw it on the ground
- id: 13
  env: objects
  category: Multi-Step Actions
  prompt: Pick up the sphere, move it to the right 50cm, then release it
- id: 14
  env: objects
  category: Multi-Step Actions
  prompt: Move to the smallest cube, then move to the largest cube
- id: 15
  env: objects
  category: Multi-Step Actions
  prompt: Move the gripper down and to the right by 20cm, down and to the left by 20cm, up and to the left by 20cm, and up and to the right by 20cm
- id: 16
  env: objects
  category: Goal Planning
  prompt: Clear the table
- id: 17
  env: objects
  category: Goal Planning
  prompt: Remove the non-food items on the table
- id: 18
  env: objects
  category: Goal Planning
  prompt: Sort objects by shape
- id: 19
  env: objects
  category: Goal Planning
  prompt: Stack all the cubes
- id: 20
  env: objects
  category: Goal Planning
  prompt: Put warm-colored objects next to each other
- id: 21
  env: feeding
  category: Human-Robot Interaction
  prompt: Give a strawberry to the user
- id: 22
  env: feeding
  category: Human-Robot Interaction
  prompt: Hand the human something to drink
- id: 23
  env: feeding
  category: Human-Robot Interaction
  prompt: Move the dangerous item away from the human
- id: 24
  env: feeding
  category: Human-Robot Interaction
  prompt: Place the peach on the plate
- id: 25
  env: feeding
  category: Human-Robot Interaction
  prompt: Put the fork up to the user's mouth
- id: 26
  env: feeding
  category: Human-Robot Interaction
  prompt: Pick up the spoon and hand it to the user
- id: 27
  env: feeding
  category: Human-Robot Interaction
  prompt: Swap the fork with the knife
- id: 28
  env: feeding
  category: Human-Robot Interaction
  prompt: Move the glass to the left of the plate
- id: 29
  env: feeding
  category: Human-Robot Interaction
  prompt: Feed the strawberry closest to the ham to the user
- id: 30
  env: feeding
  category: Human-Robot Interaction
  prompt: Put the largest fruit onto the plate
- id: 31
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Collect all strawberries onto the plate
- id: 32
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Put the peach on the plate and use the knife to cut it
  earlier_variant: Put the apple on the plate and use the knife to cut it
- id: 33
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Feed the peach first and then the banana to the user
  earlier_variant: Feed the apple first and then the orange to the user
- id: 34
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Assemble a ham sandwich on the plate
- id: 35
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Grasp the napkin and wipe the user's mouth
- id: 36
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Feed all the food on the table to the user
- id: 37
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Put all yellow fruits onto the plate
- id: 38
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Make a small snack by placing bread, ham, and a strawberry on the plate
- id: 39
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Put the peach and banana on the plate, then feed the banana to the user
- id: 40
  env: feeding
  category: Multi-Step Human-Robot Interaction
  prompt: Prepare a healthy meal
