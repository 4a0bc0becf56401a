schema_version: 1
au: 26
name: Jaw Drop
description: "The mandible is lowered by relaxation (masseter, temporalis, internal pterygoid relaxed); the lips part."
muscles: {}
rotations:                # degrees at full intensity
  jaw: 14.0
