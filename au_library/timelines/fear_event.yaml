schema_version: 1
timeline: fear_event
description: "Fear as a FACS event: onset 0.3 s, apex 1.2 s, offset 0.8 s."
fps: 24
segments:
  - {event: fear, onset: 0.3, apex: 1.2, offset: 0.8}
