schema_version: 1
expression: sadness
description: "Sadness: inner brow raiser, brow lowerer, lip corner depressor (FACS 1+4+15; EMFACS prototype, Ekman, Friesen & Hager 2002, FACS Investigator's Guide)."
aus:
  AU1: D
  AU4: C
  AU15: D
