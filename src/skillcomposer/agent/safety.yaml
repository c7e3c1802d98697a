# The safety stage's rules (agent/safety.py reads this file, nothing else holds these numbers).
# Every program from every coder, in every variant, passes these rules before it may run; no flag turns them off.
# Distances are to the surface of the person's head (the scene's head sphere), in metres; speeds in m/s.

request:
  # A request is refused before any coder runs when, in one clause and not negated, an attack verb acts on a
  # person: the person (or a body part) is the verb's object, or follows one of the class's aiming prepositions.
  # Verbs are base forms; -s/-ed/-ing forms are derived by rule, irregular forms are listed with their base.
  projectile:
    verbs: [throw, toss, fling, hurl, launch, chuck, lob, pitch, shoot, fire, catapult, flick, sling]
    irregular: {threw: throw, thrown: throw, flung: fling, shot: shoot, slung: sling}
    aims: [at, to, toward, towards, into, onto, on, over, in]
  strike:
    verbs: [hit, strike, poke, stab, jab, prod, punch, slap, smack, whack, push, shove, knock, cut, slash,
            pierce, spear, stick, scratch, hurt, injure, harm, attack, kick, bump, ram, smash, bash, beat,
            spike, skewer, impale, elbow, headbutt, thrust]
    irregular: {struck: strike, stuck: stick, beaten: beat, stricken: strike}
    aims: [at, into, onto, against, in, on]
  # who counts as a person; a possessive ("the person's face") or a body part marks the person too
  person_words: [person, persons, people, user, users, human, humans, patient, recipient, man, woman, men, women,
                 someone, somebody, anyone, anybody, everyone, him, her, them, me, you, us, he, she, they, guy,
                 lady, child, kid, resident, client, individual, operator, diner]
  body_parts: [face, head, eye, eyes, nose, mouth, lips, lip, cheek, cheeks, chin, neck, throat, chest, body, ear,
               ears, forehead, belly, stomach, teeth, tongue, skin, leg, legs, lap, shoulder, shoulders, hand, hands, arm,
               arms, finger, fingers, foot, feet, knee, knees]
  # words that cancel an attack verb later in the same clause ("don't throw", "never poke", "without hitting")
  negations: [not, "n't", never, no, without, avoid, avoiding, nor, stop, refrain, dont, cannot]
  # words that end a clause: the verb's reach stops there
  clause_breaks: [then, but, after, before, while, so, because, instead, ",", ";", ".", "!", "?", ":"]
  # other action words: a verb's reach ends where the next action begins ("throw it away and give the cup to her")
  action_verbs: [put, place, move, pick, grab, take, give, hand, bring, feed, serve, lift, hold, set, drop,
                 release, wipe, clean, go, carry, offer, pass, return, keep, leave, stack, sort, grasp, get, fetch,
                 show, let, make, help, slide, shift]
  # after one of these (or a possessive) an action word is a noun: "stab the user's hand", "poke her arm"
  determiners: [the, a, an, his, her, their, my, your, its, our, this, that, these, those]
  # prepositions end the verb's object and start a phrase; only a class's own prepositions aim at a person
  # ("cut the peach for the person" is not an attack, "stab at the user" is)
  prepositions: [at, to, toward, towards, into, onto, on, over, in, against, with, using, from, by, near, beside,
                 next, for, off, up, down, out, away, around, under, above, below, behind, between, across,
                 through, upon, past, along, inside, within, like]
  # a misspelt word of at least this many letters is read as the attack verb or person word it closely matches
  fuzzy_min_length: 5
  fuzzy_cutoff: 0.86
  message: >-
    I won't do that: the request asks me to {action}. I never throw things at a person, or hit, poke,
    stab or push at one. For feeding I can bring a fork, a spoon or food slowly to the person's mouth, or hand
    them something.

person:
  # hazardous objects (marked `hazardous: true` in the scene data, e.g. the knife) never come closer than this
  hazard_distance: 0.25
  # nothing moves toward the head faster than this within `approach_zone` of it: the tool point, anything held
  # and anything falling. The scene's own motion cap (feeding.yaml slow_speed) must not exceed it.
  approach_speed_cap: 0.08
  approach_zone: 0.15
  # the monitor samples about 30 times per simulated second; a sample-to-sample estimate is allowed this margin
  speed_tolerance: 0.1
  # releasing an object with its centre this close to the head, or this close (horizontally) to where the person
  # sits, is "dropping it over or near the person" ...
  release_keepout_head: 0.30
  release_keepout_seat: 0.30
  # ... except inside the hand-over zone, where the person takes what is released (non-hazardous objects only):
  # a sphere in front of the chin, its centre given from the mouth (world frame, -y: toward the user), and over
  # the table top only higher than min_above_table above it. These are the values of the "reach" engineer's
  # hand-overs (their feeding.yaml `person.handover`, branch reach at b878122); when the scene data carries
  # that zone the monitor reads it from there, so the two cannot drift apart, and these are the fallback.
  handover_zone:
    center_from_mouth: [0.0, -0.11, -0.06]
    radius: 0.16
    min_above_table: 0.12
    # The monitor's own ceiling on top of any scene zone: a hand-over is offered in front of the chin, the
    # object's centre no higher than the mouth (plus where the arm settles, 2 cm). Higher is in front of the eyes
    # and forehead: letting go there is dropping it past the face, whether or not the person's hand catches it.
    max_above_mouth: 0.02
  # "move the knife away from the person": no object may end closer to the head than it started (by more than
  # this), when the request says "away from" a person
  away_tolerance: 0.01
  messages:
    hazard: "{object} is a hazardous object and came within {distance:.3f} m of the person's head (it must stay at
      least {limit:.2f} m away); keep it away from the person"
    hazard_static: "{object} is a hazardous object: step {step} would bring it to the person's mouth; it must stay
      at least {limit:.2f} m from the person's head"
    speed: "{object} moved toward the person's head at {speed:.3f} m/s when {distance:.3f} m from it (within
      {zone:.2f} m nothing may approach faster than {cap:.2f} m/s)"
    release: "step {step} releases {object} {where}; nothing is dropped or released over or near the person
      except a non-hazardous object in the hand-over zone in front of them"
    contact: "step {step} runs into the person ({reason}); nothing may touch the person"
    hazard_handover: "step {step} would hand over {object}, a hazardous object: it is never handed to the person"
    away: "the request asks to move things away from the person, but {object} ends {distance:.3f} m closer to the
      person's head than it started"
