schema_version: 1
au: 28
name: Lip Suck
description: "Orbicularis oris: the lips are rolled in and sucked back over the teeth; the red parts disappear (marginal part contracted, sphincter kind)."
muscles:
  orbicularis_oris_marginalis: -1.0
  orbicularis_oris: -0.25
