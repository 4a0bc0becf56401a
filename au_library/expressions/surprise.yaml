schema_version: 1
expression: surprise
description: "Surprise: inner and outer brow raisers, slight upper lid raiser, jaw drop (FACS 1+2+5B+26; EMFACS prototype, Ekman, Friesen & Hager 2002)."
aus:
  AU1: D
  AU2: D
  AU5: B
  AU26: D
