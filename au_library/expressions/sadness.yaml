schema_version: 1
expression: sadness
description: "Sadness: inner brow raiser, brow lowerer, lip corner depressor (FACS 1+4+15; EMFACS prototype, Ekman, Friesen & Hager 2002, FACS Investigator's Guide). AU1 dominates AU4, so the inner brows rise and draw together (the oblique 'grief' brow) instead of cancelling."
aus:
  AU1: E
  AU4: B
  AU15: E
