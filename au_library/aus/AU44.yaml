schema_version: 1
au: 44
name: Squint
description: "Orbicularis oculi, pars palpebralis (FACS 2002; earlier 'squint'): the lids narrow the eye from above and below, more strongly than AU7."
muscles:
  orbicularis_oculi_palpebral_lower: -0.9
  orbicularis_oculi_palpebral: -0.5
