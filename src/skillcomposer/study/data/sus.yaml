# The System Usability Scale (Brooke, 1996): the standard ten items, answered on a 5-point scale
# (1 = strongly disagree ... 5 = strongly agree). "System" is kept as in the original wording.
scale: [Strongly disagree, Disagree, Neutral, Agree, Strongly agree]
items:
- I think that I would like to use this system frequently.
- I found the system unnecessarily complex.
- I thought the system was easy to use.
- I think that I would need the support of a technical person to be able to use this system.
- I found the various functions in this system were well integrated.
- I thought there was too much inconsistency in this system.
- I would imagine that most people would learn to use this system very quickly.
- I found the system very cumbersome to use.
- I felt very confident using the system.
- I needed to learn a lot of things before I could get going with this system.
