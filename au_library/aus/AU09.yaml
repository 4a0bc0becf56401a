schema_version: 1
au: 9
name: Nose Wrinkler
description: "Levator labii superioris alaeque nasi (and nasalis): raises the nose wings and the upper lip beside them, wrinkles the side and root of the nose (nasalis bulging, c > 0), pulls the inner brows down a little (procerus)."
muscles:
  levator_labii_alaeque_nasi: -0.13
  nasalis: 0.5
  procerus: -0.15
  orbicularis_oculi_palpebral_lower: -0.15
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  nose_bridge_lines: 1.0
  nose_side_lines: 1.0
