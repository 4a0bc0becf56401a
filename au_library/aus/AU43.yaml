schema_version: 1
au: 43
name: Eyes Closed
description: "Levator palpebrae relaxed and orbicularis oculi, pars palpebralis: the upper lids come down onto the lower ones (eyelid kind; gap 0.3 mm)."
muscles:
  levator_palpebrae: 0.42
  orbicularis_oculi_palpebral: -1.0
