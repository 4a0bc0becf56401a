schema_version: 1
au: 23
name: Lip Tightener
description: "Orbicularis oris: tightens the lips; the red parts narrow and the mouth narrows a little (sphincter kind)."
muscles:
  orbicularis_oris: -0.8
  orbicularis_oris_marginalis: -0.2
