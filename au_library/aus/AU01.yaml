schema_version: 1
au: 1
name: Inner Brow Raiser
description: "Frontalis, pars medialis: raises the inner corners of the brows; the forehead wrinkles in the centre."
muscles:
  frontalis_medial: -0.1
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  forehead_lines_medial: 1.0
  forehead_lines_lateral: 0.3
