schema_version: 1
expression: happiness
description: A felt (Duchenne) smile - cheek raiser with lip corner puller (FACS/EMFACS 6+12).
aus:
  AU6: D
  AU12: E
