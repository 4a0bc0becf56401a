schema_version: 1
au: 53
name: Head Up
description: "The head tilts back, the face turns up (pitch), 20 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  head_pitch: 20.0
