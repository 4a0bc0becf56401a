schema_version: 1
au: 10
name: Upper Lip Raiser
description: "Levator labii superioris (and its alaeque nasi slip): raises the upper lip, more at the centre than at the corners."
muscles:
  levator_labii_superioris: -0.17
