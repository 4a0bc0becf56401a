schema_version: 1
au: 6
name: Cheek Raiser
description: "Orbicularis oculi, pars orbitalis: lifts the cheek and gathers the skin toward the eye; the lower lid is pushed up (the lower-lid actuator at 0.45) and the eye narrows from below."
muscles:
  orbicularis_oculi_orbital: -0.28
  orbicularis_oculi_palpebral_lower: -0.45
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  crows_feet: 1.0
  lower_lid_bulge: 1.0
