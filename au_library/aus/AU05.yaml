schema_version: 1
au: 5
name: Upper Lid Raiser
description: "Levator palpebrae superioris: raises the upper lid (eyelid kind, 20 deg at E) so the white shows above the iris."
muscles:
  levator_palpebrae: -1.0
