"""creep_env.markdown: the one Markdown table writer."""

from __future__ import annotations

import pytest

from creep_env.markdown import markdown_table
from creep_env.scores import DOC_TABLE, TABLE_BEGIN, TABLE_END, score_refs
from creep_env.scores import markdown_table as score_table


def test_layout() -> None:
    assert markdown_table(["a", "b"], [[1, "x"], ["`y`", 2.5]]) == (
        "| a | b |\n| --- | --- |\n| 1 | x |\n| `y` | 2.5 |\n"
    )
    assert markdown_table(["only"], []) == "| only |\n| --- |\n"


def test_a_short_row_is_refused() -> None:
    with pytest.raises(ValueError, match="row 1 has 1 cells, the header 2"):
        markdown_table(["a", "b"], [[1, 2], [3]])


def test_the_docs_score_table_is_the_writer_s() -> None:
    text = DOC_TABLE.read_text(encoding="utf-8")
    committed = text.split(TABLE_BEGIN)[1].split(TABLE_END)[0].strip("\n")
    assert committed == score_table(score_refs()).strip("\n")
