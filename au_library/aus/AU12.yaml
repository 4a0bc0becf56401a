schema_version: 1
au: 12
name: Lip Corner Puller
description: "Zygomaticus major: pulls the mouth corners up and out toward the cheekbones."
muscles:
  zygomaticus_major: -0.16
