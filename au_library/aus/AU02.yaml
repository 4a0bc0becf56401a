schema_version: 1
au: 2
name: Outer Brow Raiser
description: "Frontalis, pars lateralis: raises the outer parts of the brows."
muscles:
  frontalis_lateral: -0.105
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  forehead_lines_lateral: 1.0
  forehead_lines_medial: 0.25
