schema_version: 1
timeline: happiness_event
description: "A Duchenne smile as a FACS event: onset 0.5 s, apex held 1.5 s, offset 0.8 s."
fps: 24
segments:
  - {event: happiness, onset: 0.5, apex: 1.5, offset: 0.8}
