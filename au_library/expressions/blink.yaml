schema_version: 1
expression: blink
description: "The closed apex of a blink (FACS 45); see timelines/blink.yaml for the movement."
aus:
  AU45: E
