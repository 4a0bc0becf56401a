schema_version: 1
au: 4
name: Brow Lowerer
description: "Corrugator supercilii, depressor supercilii and procerus: lower the brows and draw them together."
muscles:
  corrugator_supercilii: -0.35
  depressor_supercilii: -0.34
  procerus: -0.32
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  glabella_furrows: 1.0
  brow_bulge: 1.0
  nose_bridge_lines: 0.2   # procerus: the transverse line at the root of the nose
