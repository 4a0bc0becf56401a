schema_version: 1
expression: surprise
description: "Surprise: inner and outer brow raisers, slight upper lid raiser, jaw drop (FACS 1+2+5B+26; EMFACS prototype, Ekman, Friesen & Hager 2002): brows up, sclera shows above the iris, the jaw hangs open."
aus:
  AU1: E
  AU2: E
  AU5: B
  AU26: D
