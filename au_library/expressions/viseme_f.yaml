schema_version: 1
expression: viseme_f
description: "Speech viseme 'F/V': the lower lip drawn in under the upper teeth, upper lip slightly raised (FACS 28 on the lower lip, approximated by 28C with 10A+25A). An approximation."
aus:
  AU28: C
  AU10: A
  AU25: A
