schema_version: 1
timeline: anger_event
description: "Anger as a FACS event: onset 0.4 s, apex 1.5 s, offset 0.8 s."
fps: 24
segments:
  - {event: anger, onset: 0.4, apex: 1.5, offset: 0.8}
