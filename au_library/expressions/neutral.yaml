schema_version: 1
expression: neutral
description: The rest face; every AU at zero.
aus: {}
