schema_version: 1
au: 58
name: Head Back
description: "NOT MODELLED: FACS AU58 is a backward translation of the head (the chin pulled in), and the engine has rotation channels only; a pitch would be AU53. Posing AU58 leaves the face unchanged."
muscles: {}
