schema_version: 1
au: 7
name: Lid Tightener
description: "Orbicularis oculi, pars palpebralis: tightens the lids; the lower lid rises and straightens, the upper lid comes down a little; the eye narrows."
muscles:
  orbicularis_oculi_palpebral_lower: -0.7
  orbicularis_oculi_palpebral: -0.2
