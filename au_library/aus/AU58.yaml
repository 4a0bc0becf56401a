schema_version: 1
au: 58
name: Head Back
description: "The head pulls back (a translation along the face's -z, the chin drawn in; a pitch would be AU53), 2.5 cm at E; the neck bends to follow, its lowest row stays."
muscles: {}
translations:             # cm at full intensity
  head_forward: -2.5
