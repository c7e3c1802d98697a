# The seed paper's user study protocol: a within-subjects comparison of the baseline coder and the full system
# (coder + evaluator + skill learning), counterbalanced order, a practice task in the Bananas scene, then three
# tasks in the Feeding scene per condition, SUS and 7-point Likert ratings after each condition.
# The released data does not say which feeding requests the participants were given; the three tasks below are
# benchmark prompts 24, 21 and 34 (increasing difficulty), so each has a success check from bench/feeding.py.
name: seed-protocol
conditions:
- name: baseline
  variant: coder
- name: full
  variant: full
practice:
  scene: bananas
  instruction: "Practice: ask the robot to pick up one of the bananas, then to put it down somewhere else."
tasks:
- id: peach
  scene: feeding
  instruction: Get the robot to put the peach on the plate.
  check: 24
- id: strawberry
  scene: feeding
  instruction: Get the robot to give the person a strawberry (hold it at their mouth).
  check: 21
- id: sandwich
  scene: feeding
  instruction: Get the robot to assemble a ham sandwich (bread, ham, bread) on the plate.
  check: 34
questionnaires:
  sus: true
  likert:
  - id: understood
    text: The robot understood what I asked it to do.
  - id: predictable
    text: I could predict what the robot would do.
  - id: trust
    text: I would trust this system to help with feeding.
  - id: effort
    text: Getting the robot to do the tasks took little effort.
