schema_version: 1
timeline: contempt_event
description: "Contempt (the one-sided smirk R12C+R14D) as a FACS event: onset 0.4 s, apex 1 s, offset 0.6 s."
fps: 24
segments:
  - {event: contempt, onset: 0.4, apex: 1.0, offset: 0.6}
