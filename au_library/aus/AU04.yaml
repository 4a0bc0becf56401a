schema_version: 1
au: 4
name: Brow Lowerer
description: "Corrugator supercilii, depressor supercilii and procerus: lower the brows and draw them together."
muscles:
  corrugator_supercilii: -0.25
  depressor_supercilii: -0.25
  procerus: -0.2
