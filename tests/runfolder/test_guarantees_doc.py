"""docs/guarantees.md gives the campaigns' counts and matrix as the code that runs them counts
them (``support.campaign.guarantees_block``), not as typed by hand. Fast: no folder is made."""

from __future__ import annotations

from pathlib import Path

from support.campaign import CASES, SUBPROCESS_CASES, figure, guarantees_block

GUARANTEES = Path(__file__).resolve().parents[2] / "docs" / "guarantees.md"


def counted_block() -> str:
    text = GUARANTEES.read_text()
    start, end = text.index("<!-- counted -->\n"), text.index("\n<!-- /counted -->")
    return text[start + len("<!-- counted -->\n") : end]


def test_the_page_gives_the_campaigns_counts_and_matrix_as_the_code_counts_them():
    assert counted_block() == guarantees_block(), (
        "docs/guarantees.md is out of date: paste `cd tests && python -m support.campaign` "
        "between its <!-- counted --> marks"
    )


def test_the_figure_counts_each_case_of_the_campaign_once():
    counted = figure()
    assert counted["cases"] == len(CASES) == len(set(CASES))
    assert counted["subprocess"] == len(SUBPROCESS_CASES) == counted["doors"]
    assert f"**{counted['cases']} cases**" in GUARANTEES.read_text()
