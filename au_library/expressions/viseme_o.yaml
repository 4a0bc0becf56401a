schema_version: 1
expression: viseme_o
description: "Speech viseme 'O' (as in 'go'): lips rounded and pushed forward, jaw a little open (FACS 22C+26B; AU22 opens the lips itself). An approximation."
aus:
  AU22: C
  AU26: B
