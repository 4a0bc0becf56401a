schema_version: 1
au: 16
name: Lower Lip Depressor
description: "Depressor labii inferioris: pulls the lower lip down and a little out; the lips part and the lower teeth may show."
muscles:
  depressor_labii_inferioris: -0.19
