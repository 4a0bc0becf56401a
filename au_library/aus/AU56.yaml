schema_version: 1
au: 56
name: Head Tilt Right
description: "The head tilts toward the right shoulder, 20 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  head_roll: -20.0
