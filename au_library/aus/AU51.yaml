schema_version: 1
au: 51
name: Head Turn Left
description: "The head turns toward the subject's left (yaw about the neck pivot), 35 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  head_yaw: 35.0
