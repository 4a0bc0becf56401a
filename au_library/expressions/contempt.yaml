schema_version: 1
expression: contempt
description: "Contempt: a one-sided lip corner puller and dimpler, both at trace level (FACS R12A+R14A; EMFACS, Ekman, Friesen & Hager 2002; Matsumoto & Ekman 2004)."
aus:
  R12: A
  R14: A
