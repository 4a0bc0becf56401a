schema_version: 1
expression: anger
description: "Anger: brows lowered, upper lids raised, lids tightened, lips tightened (FACS 4+5+7+23; EMFACS prototype, Ekman, Friesen & Hager 2002)."
aus:
  AU4: D
  AU5: C
  AU7: C
  AU23: D
