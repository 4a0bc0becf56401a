schema_version: 1
timeline: greeting
description: "An eyebrow flash (AU1+AU2 as an onset/apex/offset event), then the half smile, held, and back to neutral."
fps: 24
segments:
  - {event: {AU1: C, AU2: C}, onset: 0.2, apex: 0.2, offset: 0.3}
  - {to: half_smile, over: 0.5}                   # linear: the paper's C_delta per frame
  - {hold: 0.5}
  - {to: neutral, over: 0.5, ease: ease_in_out}
