schema_version: 1
timeline: smile
description: From neutral to a full smile over one second, as the paper's Fig. 5 (25 frames, the neutral start and 24 more).
fps: 24
segments:
  - {to: happiness, over: 1.0}
