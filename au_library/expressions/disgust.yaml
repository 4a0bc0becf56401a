schema_version: 1
expression: disgust
description: "Disgust: nose wrinkler, upper lip raiser, chin raiser (FACS 9+10+17; EMFACS prototypes 9+17 and 10+17, Ekman, Friesen & Hager 2002): the nose wrinkles, the nostril wings and upper lip rise, the chin boss pushes the lower lip up."
aus:
  AU9: E
  AU10: C
  AU17: B
