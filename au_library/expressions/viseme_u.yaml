schema_version: 1
expression: viseme_u
description: "Speech viseme 'U' (as in 'food'): lips puckered and protruded, nearly closed (FACS 18+25A). An approximation."
aus:
  AU18: E
  AU25: A
