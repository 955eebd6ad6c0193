"""Every table of every page renders: in GitHub's Markdown a table's delimiter row must have as
many cells as its header, or the lines show as text; and a row with more cells than the header
loses the extra ones, one with fewer leaves cells empty. Fast: the pages are read as text."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
# the delimiter row of a table: cells of dashes, each maybe with a colon at either end
DELIMITER = re.compile(r"^\|?\s*:?-+:?\s*(\|\s*:?-+:?\s*)*\|?\s*$")


def pages() -> list[str]:
    """Every Markdown page of the repository that git tracks, as a path from its root."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "*.md"],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=True,
    )
    return sorted(path for path in listed.stdout.splitlines() if (REPO / path).is_file())


def cells(row: str) -> int:
    """How many cells a table row has: its pipes not escaped, less the outer ones."""
    text = row.strip().removeprefix("|")
    if text.endswith("|") and not text.endswith("\\|"):
        text = text[:-1]
    return len(re.split(r"(?<!\\)\|", text))


def tables(text: str) -> list[tuple[int, list[str]]]:
    """Each table of a page outside fenced code: the line number of its header and its rows
    (header, delimiter, body)."""
    lines = text.splitlines()
    found, fenced = [], False
    for i, line in enumerate(lines):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        header = lines[i - 1] if i else ""
        if fenced or not DELIMITER.match(line) or "|" not in header or header.startswith("    "):
            continue
        end = i + 1
        while end < len(lines) and "|" in lines[end] and lines[end].strip():
            end += 1
        found.append((i, lines[i - 1 : end]))
    return found


def test_the_pages_have_tables_to_check():
    assert "README.md" in pages() and "docs/pipeline.md" in pages()
    assert len(tables((REPO / "README.md").read_text())) >= 3


@pytest.mark.parametrize("page", pages())
def test_every_row_of_every_table_has_the_headers_cells(page):
    wrong = [
        f"{page}:{line}: {counts[0]} header cells, rows of {sorted(set(counts[1:]))}"
        for line, rows in tables((REPO / page).read_text())
        for counts in [[cells(row) for row in rows]]
        if len(set(counts)) > 1
    ]
    assert not wrong, wrong


def test_a_delimiter_row_with_a_cell_too_many_is_found():
    page = "| a | b |\n|---|---|---|\n| 1 | 2 |\n"
    ((line, rows),) = tables(page)
    assert line == 1 and [cells(row) for row in rows] == [2, 3, 2]
    assert cells("| `a \\| b` | c |") == 2
