schema_version: 1
au: 46
name: Wink
description: "Orbicularis oculi: one eye closes (code L46 or R46; the bilateral AU46 closes both), with a slight pull of the orbital part."
muscles:
  orbicularis_oculi_palpebral: -1.0
  orbicularis_oculi_palpebral_lower: -0.2
  orbicularis_oculi_orbital: -0.12
