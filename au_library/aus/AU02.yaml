schema_version: 1
au: 2
name: Outer Brow Raiser
description: "Frontalis, pars lateralis: raises the outer parts of the brows."
muscles:
  frontalis_lateral: -0.105
