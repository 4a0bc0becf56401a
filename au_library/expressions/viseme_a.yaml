schema_version: 1
expression: viseme_a
description: "Speech viseme 'A' (as in 'father'): lips part, jaw lowered (FACS 25+26). An approximation for lip-sync."
aus:
  AU25: C
  AU26: D
