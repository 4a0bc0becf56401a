"""``python -m facs_engine``: the ``facs-engine`` command.

``-m`` puts the current folder first on ``sys.path``, where the console script has its own folder;
it is taken off (as pip's ``__main__`` does) so that no module, and no plugin through a
``*.dist-info`` lying there, is imported from wherever the command happens to run (issue 10).
"""

import os
import sys

if sys.path and sys.path[0] in ("", os.getcwd()):
    del sys.path[0]

from .cli import main  # noqa: E402  (after the path is fixed: the CLI imports plugins by entry point)

raise SystemExit(main())
