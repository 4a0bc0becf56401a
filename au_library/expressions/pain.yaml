schema_version: 1
expression: pain
description: "Pain: brow lowerer, cheek raiser, lid tightener, nose wrinkler, upper lip raiser, eyes closed - the AUs of the Prkachin & Solomon Pain Intensity (PSPI) score (Prkachin & Solomon 2008: PSPI = AU4 + max(AU6, AU7) + max(AU9, AU10) + AU43)."
aus:
  AU4: D
  AU6: D
  AU7: D
  AU9: C
  AU10: C
  AU43: E
