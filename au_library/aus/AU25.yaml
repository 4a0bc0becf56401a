schema_version: 1
au: 25
name: Lips Part
description: "Depressor labii inferioris with a relaxed orbicularis oris (c > 0): the lips part without a jaw drop; the teeth may show."
muscles:
  depressor_labii_inferioris: -0.19
  orbicularis_oris: 0.3
  levator_labii_superioris: -0.06
