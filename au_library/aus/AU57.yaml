schema_version: 1
au: 57
name: Head Forward
description: "The head juts forward (a translation along the face's +z, not a pitch: that is AU54), 2.5 cm at E; the neck bends to follow, its lowest row stays."
muscles: {}
translations:             # cm at full intensity
  head_forward: 2.5
