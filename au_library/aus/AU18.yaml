schema_version: 1
au: 18
name: Lip Pucker
description: "Incisivii labii superioris and inferioris (with orbicularis oris): draw the mouth corners toward the midline and push the lips forward (sphincter kind)."
muscles:
  incisivii: -1.0
  orbicularis_oris: -0.7
