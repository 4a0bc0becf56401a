schema_version: 1
au: 1
name: Inner Brow Raiser
description: "Frontalis, pars medialis: raises the inner corners of the brows; the forehead wrinkles in the centre."
muscles:
  frontalis_medial: -0.1
