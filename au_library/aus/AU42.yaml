schema_version: 1
au: 42
name: Slit
description: "Levator palpebrae relaxed and orbicularis oculi, pars palpebralis: the eye is a slit, still open (FACS 2002)."
muscles:
  levator_palpebrae: 0.42
  orbicularis_oculi_palpebral: -0.8
