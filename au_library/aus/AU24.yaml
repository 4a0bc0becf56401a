schema_version: 1
au: 24
name: Lip Presser
description: "Orbicularis oris: presses the lips together; the red parts thin and the lips push back, the skin above and below bunches (sphincter kind)."
muscles:
  orbicularis_oris: -1.0
  orbicularis_oris_marginalis: -0.45
