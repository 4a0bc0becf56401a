schema_version: 1
expression: viseme_o
description: "Speech viseme 'O' (as in 'go'): lips rounded and pushed forward, jaw a little open (FACS 22+25+26B). An approximation."
aus:
  AU22: D
  AU25: B
  AU26: B
