"""Paste the generated Markdown files of results/insects/ into its README.md and rounds/.

Run from the repository root (``results/insects/make.sh`` does): every block
``<!-- BEGIN NAME -->`` ... ``<!-- END NAME -->`` of README.md and of each
``rounds/*.md`` is replaced by the current content of ``results/insects/NAME``.
"""

from __future__ import annotations

import re
from pathlib import Path

HERE = Path(__file__).resolve().parent


def paste(m: re.Match[str]) -> str:
    """One block, its body replaced by the current file it names."""
    name = m.group(1)
    body = (HERE / name).read_text(encoding="utf-8").rstrip("\n")
    return f"<!-- BEGIN {name} -->\n{body}\n<!-- END {name} -->"


def main() -> None:
    for page in [HERE / "README.md", *sorted((HERE / "rounds").glob("*.md"))]:
        text = page.read_text(encoding="utf-8")
        new = re.sub(r"<!-- BEGIN (\S+) -->\n.*?<!-- END \1 -->", paste, text, flags=re.S)
        page.write_text(new, encoding="utf-8")


if __name__ == "__main__":
    main()
