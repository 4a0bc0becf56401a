schema_version: 1
au: 62
name: Eyes Turn Right
description: "Both eyes turn toward the subject's right, 25 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  eyes_yaw: -25.0
