schema_version: 1
au: 20
name: Lip Stretcher
description: "Risorius with platysma: pulls the mouth corners out sideways, the lips flatten and stretch; little vertical motion."
muscles:
  risorius: -0.22
  platysma: -0.03
