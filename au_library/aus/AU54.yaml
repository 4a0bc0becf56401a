schema_version: 1
au: 54
name: Head Down
description: "The head bows, the face turns down (pitch), 20 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  head_pitch: -20.0
