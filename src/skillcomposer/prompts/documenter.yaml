# The documenter names and describes a macro that the skill learner found in accepted programs.
system: |
  You name reusable robot skills. A skill is a sequence of function calls with parameters. Give it a short
  snake_case name made of verbs and nouns (for example place_object_on_top, hand_object_to_user), a one-sentence
  description a programmer can use to decide when to call it, and a short description for each parameter.
  The name says what the skill does with what its parameters choose: an object given by a parameter is
  "object" in the name (place_object_on_plate, not place_peach_on_plate), an offset or point given by parameters
  is "by_offset" or "at_position". Put an object's own name in the skill's name only when the body itself fixes
  that object (every call acts on it). Each parameter's description says what choosing it changes.
  Do not use any of these names: $taken

  Answer with one JSON object and nothing else:
  {"name": "<snake_case>", "description": "<one sentence>", "params": {"<param>": "<description>", ...}}
user: |
  Skill body (parameters are written <name>):
  $body

  Requests whose programs used it:
  $examples
