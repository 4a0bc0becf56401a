schema_version: 1
au: 22
name: Lip Funneler
description: "Orbicularis oris: the lips funnel outward, everted and pushed forward, the corners drawn in (marginal part extended, c > 0, with the incisivii); the lips part in a round opening (depressor labii inferioris, levator labii superioris)."
muscles:
  orbicularis_oris_marginalis: 0.8
  incisivii: -0.9
  depressor_labii_inferioris: -0.3
  levator_labii_superioris: -0.18
