schema_version: 1
expression: viseme_m
description: "Speech viseme 'M/B/P': lips pressed together (FACS 24). An approximation."
aus:
  AU24: D
