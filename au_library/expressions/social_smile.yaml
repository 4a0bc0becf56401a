schema_version: 1
expression: social_smile
description: "A social (non-Duchenne) smile: lip corner puller alone, no cheek raiser (FACS 12; Ekman, Davidson & Friesen 1990)."
aus:
  AU12: D
