schema_version: 1
au: 15
name: Lip Corner Depressor
description: "Depressor anguli oris (triangularis): pulls the mouth corners down."
muscles:
  depressor_anguli_oris: -0.28
