"""``python -m creep_env.cli``: the same as the ``creep`` command."""

import sys

from creep_env.cli import main

sys.exit(main())
