schema_version: 1
au: 61
name: Eyes Turn Left
description: "Lateral and medial recti: both eyes turn toward the subject's left, 25 deg at E."
muscles: {}
rotations:                # degrees at full intensity
  eyes_yaw: 25.0
