schema_version: 1
au: 6
name: Cheek Raiser
description: "Orbicularis oculi, pars orbitalis: lifts the cheek and gathers the skin toward the eye."
muscles:
  orbicularis_oculi_orbital: -0.25
