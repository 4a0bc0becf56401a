schema_version: 1
au: 11
name: Nasolabial Deepener
description: "Zygomaticus minor: pulls the upper lip above the corner up and out; the nasolabial furrow deepens."
muscles:
  zygomaticus_minor: -0.14
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  nasolabial_fold: 0.8
