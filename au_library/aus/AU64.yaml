schema_version: 1
au: 64
name: Eyes Down
description: "Inferior recti: both eyes look down, 20 deg at E; the upper lids follow down (palpebral orbicularis at 0.35)."
muscles:
  orbicularis_oculi_palpebral: -0.35
rotations:                # degrees at full intensity
  eyes_pitch: -20.0
