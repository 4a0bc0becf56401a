schema_version: 1
expression: half_smile
description: "A one-sided smile: the left lip corner pulled up (L12), a slight cheek raise on that side (L6)."
aus:
  L12: D          # a FACS letter A-E or a number in 0..1
  L6: B
