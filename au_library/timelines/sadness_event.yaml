schema_version: 1
timeline: sadness_event
description: "Sadness as a FACS event: slow onset 0.8 s, apex 2 s, slow offset 1.2 s."
fps: 24
segments:
  - {event: sadness, onset: 0.8, apex: 2.0, offset: 1.2}
