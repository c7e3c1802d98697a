# The "Try" row under the chat, per scene: requests a new user can click to see the arm work. Each one must be a
# request the offline planner reads into a program in that scene's start layout (tests/test_ui_advice.py runs them).
objects: ["Stack all the cubes", "Put the red cube on the blue cube", "Move the sphere 10 cm to the left"]
feeding: ["Feed the person a strawberry", "Give the person the cup", "Put the ham on the plate"]
bananas: ["Line up the bananas", "Put Banana1 next to Banana2", "Move Banana3 10 cm to the left"]
