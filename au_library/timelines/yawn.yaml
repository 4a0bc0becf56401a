schema_version: 1
timeline: yawn
description: "A yawn: the mouth opens over 1.5 s, holds 1.5 s, closes over 1.5 s."
fps: 24
segments:
  - {event: yawn, onset: 1.5, apex: 1.5, offset: 1.5}
