schema_version: 1
au: 17
name: Chin Raiser
description: "Mentalis: pushes the chin boss and the lower lip up; the chin wrinkles and the lower lip pouts. Modelled with the paper's bulging (c > 0) of fibres from below the chin; the lip contact stays."
muscles:
  mentalis: 0.25
wrinkles:   # regions of the face file's appearance.wrinkles, weight at full intensity
  chin_dimpling: 1.0
  mentolabial_furrow: 0.8
