schema_version: 1
au: 12
name: Lip Corner Puller
description: "Zygomaticus major: pulls the mouth corners up and out toward the cheekbones."
muscles:
  zygomaticus_major: -0.16
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  nasolabial_fold: 1.0
