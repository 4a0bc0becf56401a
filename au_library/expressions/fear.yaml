schema_version: 1
expression: fear
description: "Fear: brows raised and drawn together, upper lids raised, lips stretched, jaw dropped (FACS 1+2+4+5+20+26; EMFACS prototype, Ekman, Friesen & Hager 2002). The eyes are wide: no lid tightener, so fear does not squint."
aus:
  AU1: E
  AU2: D
  AU4: B
  AU5: E
  AU20: D
  AU26: C
