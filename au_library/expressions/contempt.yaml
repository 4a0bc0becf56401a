schema_version: 1
expression: contempt
description: "Contempt: a one-sided smirk, the right lip corner tightened and pulled back with a slight pull up (FACS R14D+R12C; EMFACS R12A+R14A at trace level is `contempt_trace`; Ekman, Friesen & Hager 2002; Matsumoto & Ekman 2004)."
aus:
  R12: C
  R14: D
