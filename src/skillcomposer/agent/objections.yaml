# What the generate-test loop does with an evaluator's objection and with a coder that makes no progress.
# Read by agent/objections.py; `--evaluator strict|lenient` (loop.evaluator_policy) picks a policy.
policies:
  # The paper's loop: every objection sends the program back to the coder, every try is used.
  strict:
    dismiss_contradicted: false
    objection_rounds: null        # null: no bound, an objection always blocks
    stop_on_repeat: false
  # For users with small local models: an objection whose premise the validator or the dry run has just
  # disproved is dismissed; any other objection to a program that passed both sends it back at most
  # `objection_rounds` times, then the program runs and the reply shows the objection; a coder that writes a
  # program it already wrote is stopped (the checks are deterministic: it would fail the same way again).
  lenient:
    dismiss_contradicted: true
    objection_rounds: 1
    stop_on_repeat: true

# Kinds of factual premise an objection can rest on, each with the check that settles it and the phrasings
# that state it (Python regular expressions, matched case-insensitively against the objection text).
# A premise is contradicted only when its check passed; one with `needs_mention` also needs the sentence to
# name something the scene or the function list really has (so "the user asked for a blue ball, which is not in the scene"
# about an absent ball is not dismissed).
claims:
  names:
    settled_by: validator
    needs_mention: true
    patterns:
      - "\\b(does not|doesn't|do not|don't|did not) exist"
      - "\\bnon-?existent\\b"
      - "\\bno (such )?(object|item|function|primitive|skill)s? (named|called|with (that|this|the) name)"
      - "\\bno such (object|item|thing|function|name)"
      - "\\b(is|are)(n't| not) (in|on|part of|present in|listed in|found in|among) the (scene|objects|function list|functions|available)"
      - "\\bnot (in|found in|present in|listed in) the (scene|objects|function list)"
      - "\\b(unknown|invalid|undefined|unrecognized|unrecognised) (object|name|function|argument|parameter)"
      - "\\bnot an? (valid|known|existing) (object|name|function|argument)"
      - "\\bthere (is|are) no\\b.{0,40}\\b(named|called|in the scene|on the table)\\b"
  # "There is no object with that name": about the names the program uses, all of which the validator found.
  program_names:
    settled_by: validator
    patterns:
      - "\\b(no|not an?|unknown|invalid) (object|item|function)s? (with|by|of) (that|this|the|such an?|these|those) names?\\b"
      - "\\b(that|this|the given) (object )?name (does not|doesn't|is not|isn't) (exist|valid|known|in the scene)"
  reach:
    settled_by: dry_run
    patterns:
      - "\\b(out of|beyond|outside( of)?) (the )?(arm's |robot's )?(reach|workspace)"
      - "\\b(can ?not|can't|unable to|could not|couldn't) (be )?reach"
      - "\\bunreachable\\b"
  # Preconditions the simulator enforces: a grasp fails when the gripper already holds something, a release
  # when it holds nothing. A claim about one is settled only for a program that makes that call.
  held_full:
    settled_by: dry_run
    requires_call: grasp_object
    patterns:
      - "\\balready (holding|holds|carrying|has)\\b"
  held_empty:
    settled_by: dry_run
    requires_call: release_object
    patterns:
      - "\\bnothing (is )?(to release|to drop|held when)"
      - "\\b(releases?|releasing|drops?|dropping)\\b.{0,30}\\b(without|before) (first )?(grasping|picking|holding)"
      - "\\bnot holding anything (to release|when (it )?releas)"
