schema_version: 1
au: 22
name: Lip Funneler
description: "Orbicularis oris: the lips funnel forward, a little everted, the corners drawn in (incisivii, the marginal part extended c > 0, the ring tightened so only the middle opens); the lips part in a small round opening (depressor labii inferioris, a touch of levator labii superioris)."
muscles:
  levator_labii_superioris: -0.04
  orbicularis_oris: -0.7
  orbicularis_oris_marginalis: 0.4
  incisivii: -1.0
  depressor_labii_inferioris: -0.3
