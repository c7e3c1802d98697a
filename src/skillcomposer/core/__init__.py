"""The contracts every room shares, at the bottom of the layers: the error base, the role protocols and their
request/reply types, the world protocol the loop and the faces drive, and the outcomes of primitive calls.

Pure: imports only the standard library and `program/` (no simulator, model client, UI or storage).
"""
