schema_version: 1
au: 27
name: Mouth Stretch
description: "Pterygoids and digastric: the mandible is pulled far down; the mouth is stretched open."
muscles: {}
rotations:                # degrees at full intensity
  jaw: 28.0
