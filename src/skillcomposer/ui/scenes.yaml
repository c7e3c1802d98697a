# What the page shows a new user per scene.
# view: the camera preset a tab starts in (front, user, top, side). In Feeding the arm works from the near side,
#   facing the person, so from the front or the user's seat it hides the person and most of the table.
# examples: the "Try" row under the chat, requests to click and watch. Each must be one the offline planner reads
#   into a program in that scene's start layout (tests/test_ui_advice.py runs them).
objects:
  view: front
  examples: ["Stack all the cubes", "Put the red cube on the blue cube", "Move the sphere 10 cm to the left"]
feeding:
  view: side
  examples: ["Feed the person a strawberry", "Give the person the cup", "Put the ham on the plate"]
bananas:
  view: front
  examples: ["Line up the bananas", "Put Banana1 next to Banana2", "Move Banana3 10 cm to the left"]
