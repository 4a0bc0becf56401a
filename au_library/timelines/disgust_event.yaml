schema_version: 1
timeline: disgust_event
description: "Disgust as a FACS event: onset 0.4 s, apex 1.2 s, offset 0.7 s."
fps: 24
segments:
  - {event: disgust, onset: 0.4, apex: 1.2, offset: 0.7}
