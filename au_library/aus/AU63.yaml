schema_version: 1
au: 63
name: Eyes Up
description: "Superior recti: both eyes look up, 20 deg at E; the upper lids follow up (levator palpebrae at 0.85, about as far as the iris)."
muscles:
  levator_palpebrae: -0.85
rotations:                # degrees at full intensity
  eyes_pitch: 20.0
