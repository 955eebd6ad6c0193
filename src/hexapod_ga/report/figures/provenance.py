"""The provenance footer under every figure: the runs' setting, commit and budget, broken into
lines that fit the figure's width; and any title broken between words to fit it the same way.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)

from hexapod_ga.report import labels  # noqa: E402

FOOTER_WIDTH = 0.96  # of the figure's width, that a footer line may take


def provenance_footer(fig: plt.Figure, *metas: dict) -> None:
    """The provenance of the settings drawn, below the axes: the fields they share, then each
    setting's own, broken between fields into lines that fit the figure's width."""
    shared, *own = labels.provenance_groups(metas)
    lines = _fit(fig, shared, ", ") + _fit(fig, [", ".join(group) for group in own], "; ")
    # 5 % of the height for one line, and ~0.17 in for each further line of small text
    bottom = 0.05 + 0.17 * (len(lines) - 1) / fig.get_size_inches()[1]
    fig.get_layout_engine().set(rect=(0, bottom, 1, 1 - bottom))
    fig.text(0.5, 0.01, "\n".join(lines), ha="center", va="bottom", fontsize="small")


def fitted(fig: plt.Figure, text: str, fontsize: str = "large") -> str:
    """``text`` broken between words into lines no wider than the figure allows, measured as
    drawn in ``fontsize`` (its own line breaks kept): a title that cannot run off the figure."""
    return "\n".join(
        "\n".join(_fit(fig, line.split(" "), " ", fontsize)) for line in text.split("\n")
    )


def _fit(
    fig: plt.Figure, pieces: Sequence[str], separator: str, fontsize: str = "small"
) -> list[str]:
    """The pieces joined by the separator, a new line begun before a piece that would make the
    line wider than the figure allows (measured as drawn, in ``fontsize``: the footer's)."""
    renderer = fig.canvas.get_renderer()
    limit = FOOTER_WIDTH * fig.bbox.width

    def width(text: str) -> float:
        probe = fig.text(0, 0, text, fontsize=fontsize)
        extent = probe.get_window_extent(renderer).width
        probe.remove()
        return extent

    lines: list[str] = []
    for piece in pieces:
        joined = f"{lines[-1]}{separator}{piece}" if lines else piece
        if lines and width(joined) <= limit:
            lines[-1] = joined
        else:
            if lines:
                lines[-1] += separator.rstrip()
            lines.append(piece)
    return lines
