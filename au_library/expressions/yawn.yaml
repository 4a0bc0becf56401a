schema_version: 1
expression: yawn
description: "The apex of a yawn: mouth stretched wide open, eyes closed, brows raised (FACS 1+2+27+43, with 26; a common coding of a yawn)."
aus:
  AU1: B
  AU2: B
  AU27: E
  AU43: D
