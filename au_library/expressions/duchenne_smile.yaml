schema_version: 1
expression: duchenne_smile
description: "A felt (Duchenne) smile: cheek raiser with lip corner puller (FACS 6+12; Ekman, Davidson & Friesen 1990)."
aus:
  AU6: D
  AU12: E
