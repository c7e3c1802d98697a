# How people write, beyond the lexicon: data the planner's normalising pass (phrasing.py, spelling.py, needs.py,
# arrange.py) reads before and after the clause parser. General rules over word classes, not whole requests.

# Contractions, expanded before splitting into words ("aren't" keeps its negation; "I'm" is not "I" + metres).
contractions:
  "n't": " not"
  "can't": "can not"
  "won't": "will not"
  "'m": " am"
  "'re": " are"
  "'ve": " have"
  "'ll": " will"
  "'d": " would"
  "she's": "she is"
  "he's": "he is"
  "it's": "it is"
  "that's": "that is"
  "there's": "there is"
  "what's": "what is"

# Politeness, hedges and chat: dropped wherever they stand. (The lexicon's stopwords are dropped by the parser.)
filler_words: [pls, plz, please, u, ur, um, uh, er, hmm, hey, hi, hello, maybe, perhaps, probably, think, guess,
  thx, ty, cheers, am, help, mind, quick, quickly, dear, buddy, kindly, shaped, sized, colored, coloured,
  whichever, whatever, my, our]
# Filler phrases, longest first: quantities of one thing ("a piece of fruit") and vague amounts ("a bit").
filler_phrases: [a little bit of, a little bit, a bit of, a piece of, a slice of, piece of, pieces of, a bit,
  a tiny bit, just a bit, some of the]

# "move the cup so that it stands to the right of the plate": a result clause restating where the object ends
# up. A marker, a pronoun and a posture verb are dropped; the relation after them stays the destination.
result_clause:
  markers: [so that, so, such that, in order that]
  subjects: [it, they, them, its, both]
  verbs: [stand, stands, standing, lie, lies, lying, sit, sits, sitting, rest, rests, resting, be, is, are, ends,
    end, ends up, end up, stay, stays, remain, remains, goes, go, sits, gets, get]

# Indirect requests: a state of the person that calls for handing over something of a category. A verbless
# clause with one becomes "give the <category>"; a clause naming the object takes it ("he's hungry: the peach").
needs:
  thirsty: drink
  thirst: drink
  parched: drink
  hungry: food
  hunger: food
  starving: food
  peckish: food
# A verbless clause with one of these and an object is a request to hand it over ("I want something to drink").
wish_words: [want, wants, need, needs, would like, could use, wish]

# Nouns for arrangements: "put the cubes in a stack", "make a tower out of the blocks" -> stack them.
arrangements:
  stack: [stack, tower, pile, heap, column]
# Words that join the arrangement noun to its members ("a tower out of the cubes", "a pile of blocks").
arrangement_links: [in, into, as, out of, of, with, from, using]

# Spelling correction of words that are neither in the lexicon nor in the scene (rapidfuzz, Damerau-Levenshtein).
spelling:
  min_length: 3          # shorter words are never corrected
  long_word: 8           # words at least this long may be off by two edits, shorter ones by one
  # A word this common in English (symspellpy's frequency dictionary) is a real word, not a misspelling: "mum"
  # is not a misspelt "mug", nor "once" "one"; rarer forms ("appel", "blu", "orang") may still be corrected.
  english_min_count: 3000000
