"""Paste the generated Markdown files of results/insects/ into its README.md.

Run from the repository root (``results/insects/make.sh`` does): every block
``<!-- BEGIN NAME -->`` ... ``<!-- END NAME -->`` of README.md is replaced by the
current content of ``results/insects/NAME``.
"""

from __future__ import annotations

import re
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main() -> None:
    readme = HERE / "README.md"
    text = readme.read_text(encoding="utf-8")

    def paste(m: re.Match[str]) -> str:
        name = m.group(1)
        body = (HERE / name).read_text(encoding="utf-8").rstrip("\n")
        return f"<!-- BEGIN {name} -->\n{body}\n<!-- END {name} -->"

    new = re.sub(r"<!-- BEGIN (\S+) -->\n.*?<!-- END \1 -->", paste, text, flags=re.S)
    readme.write_text(new, encoding="utf-8")


if __name__ == "__main__":
    main()
