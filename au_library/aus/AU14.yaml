schema_version: 1
au: 14
name: Dimpler
description: "Buccinator: tightens the mouth corners and pulls them back into the cheek; a dimple forms beside the corner."
muscles:
  buccinator: -0.3
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  dimple: 1.0
