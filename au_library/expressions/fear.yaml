schema_version: 1
expression: fear
description: "Fear: brows raised and drawn together, upper lids raised, lids tightened, lips stretched, jaw dropped (FACS 1+2+4+5+7+20+26; EMFACS prototype, Ekman, Friesen & Hager 2002)."
aus:
  AU1: D
  AU2: C
  AU4: C
  AU5: D
  AU7: B
  AU20: D
  AU26: C
