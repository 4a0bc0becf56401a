schema_version: 1
au: 41
name: Lid Droop
description: "Relaxation of levator palpebrae superioris (c > 0): the upper lid droops a little (FACS 2002)."
muscles:
  levator_palpebrae: 0.42
