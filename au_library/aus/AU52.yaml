schema_version: 1
au: 52
name: Head Turn Right
description: "The head turns toward the subject's right, 35 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  head_yaw: -35.0
