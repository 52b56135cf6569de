"""``python -m agents.extensions --markdown``: print the extensions' option table."""

from __future__ import annotations

import sys

from agents.extensions import option_table

if __name__ == "__main__":
    if sys.argv[1:] != ["--markdown"]:
        raise SystemExit("usage: python -m agents.extensions --markdown")
    sys.stdout.write(option_table())
