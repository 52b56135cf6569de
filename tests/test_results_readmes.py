"""results/ opens with the answer: every README is one screen first (the question, the
answer, the table that shows it, the command that regenerates it) and at most 10 KB;
the long story is in rounds/ files that the README links and whose links resolve."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "results"
READMES = sorted(RESULTS.rglob("README.md"))
PAGES = sorted(RESULTS.rglob("*.md"))
ROUNDS = sorted(RESULTS.glob("*/rounds/*.md"))
MAX_BYTES = 10 * 1024
SCREEN = 60  # lines
LINK = re.compile(r"\]\(([^)\s]+)\)")
TABLE = re.compile(r"^\|\s*-{3}", re.M)
COMMAND = re.compile(r"^```sh$|`(?:creep|python|sh|make) [^`]+`", re.M)


def _rel(path: Path) -> str:
    return str(path.relative_to(REPO))


def test_the_pages_are_found() -> None:
    assert len(READMES) >= 6 and len(ROUNDS) >= 20


@pytest.mark.parametrize("readme", READMES, ids=_rel)
def test_readme_is_one_screen_first_and_small(readme: Path) -> None:
    text = readme.read_text(encoding="utf-8")
    assert len(text.encode()) <= MAX_BYTES, f"{_rel(readme)}: over 10 KB; move text to rounds/"
    screen = "\n".join(text.splitlines()[:SCREEN])
    assert "**Question" in screen, f"{_rel(readme)}: no question in its first {SCREEN} lines"
    assert "**Answer" in screen, f"{_rel(readme)}: no answer in its first {SCREEN} lines"
    assert TABLE.search(screen), f"{_rel(readme)}: no table in its first {SCREEN} lines"
    assert COMMAND.search(screen), f"{_rel(readme)}: no command in its first {SCREEN} lines"


@pytest.mark.parametrize("page", PAGES, ids=_rel)
def test_relative_links_resolve(page: Path) -> None:
    for target in LINK.findall(page.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:|#", target):
            continue
        path = (page.parent / target.split("#")[0]).resolve()
        assert path.exists(), f"{_rel(page)}: the link {target} leads nowhere"


def test_every_rounds_page_is_linked_from_a_readme() -> None:
    linked = {
        (readme.parent / target).resolve()
        for readme in READMES
        for target in LINK.findall(readme.read_text(encoding="utf-8"))
    }
    orphans = [_rel(p) for p in ROUNDS if p.resolve() not in linked]
    assert not orphans, f"rounds pages no README links: {orphans}"


@pytest.mark.parametrize("page", PAGES, ids=_rel)
def test_pasted_blocks_name_files_that_exist(page: Path) -> None:
    # results/insects/paste.py and results/hexapod/make.sh fill these from the study folder
    study = page.parent.parent if page.parent.name == "rounds" else page.parent
    for name in re.findall(r"<!-- BEGIN (\S+) -->", page.read_text(encoding="utf-8")):
        assert (study / name).is_file(), f"{_rel(page)}: pastes {name}, which is not there"
