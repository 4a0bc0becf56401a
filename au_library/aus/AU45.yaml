schema_version: 1
au: 45
name: Blink
description: "Orbicularis oculi, pars palpebralis: a quick closing and opening of both eyes; the pose is the closed apex (play it as an event, see timelines/blink.yaml)."
muscles:
  orbicularis_oculi_palpebral: -1.0
  orbicularis_oculi_palpebral_lower: -0.1
