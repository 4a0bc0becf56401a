schema_version: 1
au: 57
name: Head Forward
description: "NOT MODELLED: FACS AU57 is a forward translation of the head (the neck juts forward), and the engine has rotation channels only; a pitch about the neck pivot would be a different movement (AU54). Posing AU57 leaves the face unchanged."
muscles: {}
