schema_version: 1
expression: contempt_trace
description: "Contempt at trace level, as EMFACS lists it: a one-sided lip corner puller and dimpler (FACS R12A+R14A; Ekman, Friesen & Hager 2002; Matsumoto & Ekman 2004). Barely visible; `contempt` is the default-strength smirk."
aus:
  R12: A
  R14: A
