schema_version: 1
au: 13
name: Sharp Lip Puller
description: "Levator anguli oris (caninus): pulls the mouth corners sharply up, more steeply than AU12 (FACS 2002 name; earlier 'Cheek Puffer')."
muscles:
  levator_anguli_oris: -0.14
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  nasolabial_fold: 0.8
