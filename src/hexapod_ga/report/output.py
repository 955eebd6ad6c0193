"""How the report writes what people look at: figures as PDF and PNG, tables as booktabs LaTeX,
and the pieces they share: the dot-and-bar panel, the number cells.

Both are written atomically (``hexapod_ga.runfolder``) and carry no dates, so the same summary
gives the same bytes.
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hexapod_ga.report import labels
from hexapod_ga.runfolder import atomic

if TYPE_CHECKING:
    import matplotlib.pyplot as plt

FORMATS = ("pdf", "png")
_METADATA = {"pdf": {"CreationDate": None, "ModDate": None}, "png": {"Software": None}}


def pyplot() -> ModuleType:
    """``matplotlib.pyplot`` on the Agg backend (files only, no display), imported on first use:
    the commands that write tables and summaries import this module and draw nothing, and
    matplotlib with seaborn costs them about 1.5 s of start-up each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot

    return matplotlib.pyplot


@contextlib.contextmanager
def fixed_jitter(seed: int = 0) -> Iterator[None]:
    """Draw with seaborn's jitter from a fixed state: seaborn takes it from numpy's global
    generator, so that without this the same summary would give other bytes at each drawing.
    The global state is restored afterwards."""
    state = np.random.get_state()  # noqa: NPY002  (seaborn reads the global generator)
    np.random.seed(seed)  # noqa: NPY002
    try:
        yield
    finally:
        np.random.set_state(state)  # noqa: NPY002


def save_figure(fig: plt.Figure, out: Path, stem: str) -> list[Path]:
    """Write ``out/stem.pdf`` and ``out/stem.png`` (150 dpi), close the figure, return the paths."""
    written = []
    for fmt in FORMATS:
        buffer = io.BytesIO()
        fig.savefig(buffer, format=fmt, dpi=150, metadata=_METADATA[fmt])
        path = Path(out) / f"{stem}.{fmt}"
        atomic.atomic_write_bytes(path, buffer.getvalue())
        written.append(path)
    pyplot().close(fig)
    return written


def booktabs_tabular(
    *,
    columns: str,
    head1: Sequence[str],
    rules: Sequence[str],
    head2: Sequence[str],
    body: Sequence[str],
) -> list[str]:
    """The lines of a booktabs ``tabular`` with a two-row header."""
    return [
        rf"\begin{{tabular}}{{{columns}}}",
        r"\toprule",
        " & ".join(head1) + r" \\",
        " ".join(rules),
        " & ".join(head2) + r" \\",
        r"\midrule",
        *body,
        r"\bottomrule",
        r"\end{tabular}",
    ]


def booktabs_table(
    *,
    caption: str,
    label: str,
    tabcolsep: str,
    columns: str,
    head1: Sequence[str],
    rules: Sequence[str],
    head2: Sequence[str],
    body: Sequence[str],
    more: Sequence[Sequence[str]] = (),
) -> str:
    """A ``table`` float holding a booktabs ``tabular`` with a two-row header, and below it the
    ``more`` tabulars (each the lines of :func:`booktabs_tabular`), under one caption."""
    lines = [
        r"\begin{table}[ht]",
        r"\centering",
        rf"\caption{{{caption}}}",
        rf"\label{{{label}}}",
        r"\footnotesize",
        rf"\setlength{{\tabcolsep}}{{{tabcolsep}}}",
        *booktabs_tabular(columns=columns, head1=head1, rules=rules, head2=head2, body=body),
    ]
    for tabular in more:
        lines += [r"\par\medskip", *tabular]
    lines.append(r"\end{table}")
    return "\n".join(lines) + "\n"


def block_rows(
    parts: Sequence[tuple[pd.DataFrame, dict]],
    heading: Callable[[dict], str],
    cells: Callable[[pd.Series], list[str]],
    width: int,
) -> list[str]:
    """A table's body rows: per part (a setting's numbers and meta) its rows, each part headed
    by ``heading(meta)`` across ``width`` columns when there is more than one."""
    body: list[str] = []
    for i, (table, meta) in enumerate(parts):
        if len(parts) > 1:
            body += [r"\midrule"] if i else []
            body.append(rf"\multicolumn{{{width}}}{{l}}{{{heading(meta)}}} \\")
        for _, row in table.iterrows():
            body.append(" & ".join(cells(row)) + r" \\")
    return body


def dots_and_bars(
    ax: plt.Axes,
    data: pd.DataFrame,
    *,
    x: str,
    y: str,
    order: Sequence[str],
    strategies: Sequence[str],
    palette: dict[str, str],
    estimator: str = "mean",
    jitter: float,
    size: float,
    markersize: float,
    legend: bool = False,
) -> None:
    """One dot per run and a bar at the ``estimator`` over them, per ``x`` category and
    strategy (side by side), on one axes: the final-best and the robustness figures' panels."""
    import seaborn as sns

    common = dict(
        data=data, x=x, y=y, hue="strategy", order=order, hue_order=strategies, palette=palette
    )
    with fixed_jitter():
        sns.stripplot(**common, dodge=True, jitter=jitter, size=size, legend=legend, ax=ax)
    sns.pointplot(
        **common,
        dodge=0.8 - 0.8 / max(len(strategies), 1),
        estimator=estimator,
        errorbar=None,
        markers="_",
        markersize=markersize,
        linestyle="none",
        legend=False,
        ax=ax,
    )


def fixed(value: float | None) -> str | None:
    """Two decimals, or None for a missing number."""
    if value is None or not np.isfinite(value):
        return None
    return f"{value:.2f}"


def p_value_cell(text: str) -> str:
    """A p-value's text (``labels.p_value_text``) as a LaTeX cell: its ``<`` in math mode."""
    return f"${text}$" if text.startswith("<") else text


def largest(cells: Iterable[str | None]) -> str | None:
    """The largest of a row's two-decimal cells (:func:`fixed`), the one set in bold; None if
    none is shown."""
    shown = [float(cell) for cell in cells if cell is not None]
    return fixed(max(shown)) if shown else None


def comparison_cells(p_holm: float, a12: float) -> list[str]:
    """A test's two cells: p_Holm (``--`` where no test was done) and A12."""
    return [p_value_cell(labels.p_value_text(p_holm)), fixed(a12) or "--"]
