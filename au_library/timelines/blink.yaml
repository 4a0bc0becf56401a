schema_version: 1
timeline: blink
description: "A spontaneous blink (AU45): closing 0.1 s, closed 0.05 s, opening 0.15 s (about 300 ms in all)."
fps: 24
segments:
  - {event: blink, onset: 0.1, apex: 0.05, offset: 0.15}
