schema_version: 1
timeline: surprise_event
description: "Surprise as a FACS event: fast onset 0.2 s, short apex 0.8 s, offset 0.6 s (surprise is the briefest emotion)."
fps: 24
segments:
  - {event: surprise, onset: 0.2, apex: 0.8, offset: 0.6}
