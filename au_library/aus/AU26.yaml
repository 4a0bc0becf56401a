schema_version: 1
au: 26
name: Jaw Drop
description: "The mandible is lowered by relaxation; the lips part."
muscles: {}
rotations:
  jaw: 14.0   # degrees at full intensity
