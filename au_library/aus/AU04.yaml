schema_version: 1
au: 4
name: Brow Lowerer
description: "Corrugator supercilii, depressor supercilii and procerus: lower the brows and draw them together."
muscles:
  corrugator_supercilii: -0.35
  depressor_supercilii: -0.28
  procerus: -0.3
