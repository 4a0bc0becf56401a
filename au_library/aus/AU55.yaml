schema_version: 1
au: 55
name: Head Tilt Left
description: "The head tilts toward the left shoulder (roll: the crown goes to the subject's left), 20 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  head_roll: 20.0
