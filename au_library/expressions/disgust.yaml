schema_version: 1
expression: disgust
description: "Disgust: nose wrinkler, lip corner depressor, lower lip depressor (FACS 9+15+16; EMFACS prototype, Ekman, Friesen & Hager 2002)."
aus:
  AU9: D
  AU15: C
  AU16: C
