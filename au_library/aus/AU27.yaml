schema_version: 1
au: 27
name: Mouth Stretch
description: "The mandible is pulled far down; the mouth is stretched open."
muscles: {}
rotations:
  jaw: 28.0   # degrees at full intensity
