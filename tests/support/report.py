"""Reading the report's outputs in tests: figure names, PDF pages, LaTeX tables, pdflatex."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from hexapod_ga.config import choices

ENGINE = "pybullet"
FITNESS = "paper"
LATEX_PACKAGES = "texlive-latex-base texlive-latex-recommended"


# -- figures ----------------------------------------------------------------------------------
def expected_figure_stems(
    engine: str = ENGINE,
    conditions: tuple[str, ...] = choices.conditions(6),
    fitness: str = FITNESS,
) -> list[str]:
    """One setting's figures, as paths in reports/figures/ without the suffix."""
    stems = [
        f"{kind}_ablate-{ablate}"
        for ablate in conditions
        for kind in ("mean-fitness", "max-fitness")
    ]
    stems += ["summary-grid", "final-best", "decentralized-vs-others"]
    return [f"{engine}/{fitness}/{stem}" for stem in stems]


COMPARISON_STEMS = ["engines-final-best", "engines-max-fitness"]


FITNESS_COMPARISON_STEMS = ["fitnesses-final-best", "fitnesses-max-fitness"]


# A damaged setting's meta keys: the longest titles a figure gets, to draw on the narrowest figures
DAMAGED_META = {"damage": {"leg": "1", "mode": "locked", "at": 600}}


def edges_drawn_on(fig) -> list[str]:
    """The edges of a figure, as drawn into its PNG, that something dark reaches (a title, a
    label, a legend or a footer running past the edge and cut off there): none in a figure
    whose texts all fit, as constrained layout leaves a margin round everything it places."""
    import numpy as np

    fig.canvas.draw()
    darkest = np.asarray(fig.canvas.buffer_rgba())[..., :3].min(axis=2)
    edges = {
        "left": darkest[:, :2],
        "right": darkest[:, -2:],
        "top": darkest[:2, :],
        "bottom": darkest[-2:, :],
    }
    return [name for name, pixels in edges.items() if (pixels < 128).any()]


def overlapping_texts(fig) -> list[tuple[str, str]]:
    """Pairs of a drawn figure's titles, axis labels, legend texts and footers that overlap
    (tick labels left out: matplotlib keeps some it does not draw)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    texts = [*fig.texts, fig._suptitle, fig._supxlabel, fig._supylabel]
    for ax in fig.axes:
        texts += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
    for legend in [*fig.legends, *(ax.get_legend() for ax in fig.axes)]:
        if legend is not None:
            texts += [legend.get_title(), *legend.get_texts()]
    unique = list({id(t): t for t in texts if t is not None}.values())  # suptitle is in texts
    drawn = [t for t in unique if t.get_visible() and t.get_text().strip()]
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in drawn]
    return [
        (one, other)
        for k, (one, box) in enumerate(boxes)
        for other, second in boxes[k + 1 :]
        if box.overlaps(second)
    ]


def figure_files(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())


def pdf_pages(path: Path) -> int:
    if shutil.which("pdfinfo"):
        info = subprocess.run(["pdfinfo", str(path)], capture_output=True, text=True, check=True)
        return int(re.search(r"^Pages:\s+(\d+)", info.stdout, re.M).group(1))
    return len(re.findall(rb"/Type\s*/Page[^s]", path.read_bytes()))


# -- the table --------------------------------------------------------------------------------
CELL = re.compile(r"\$(?:\\mathbf\{)?(?P<mean>[\d.]+)\}? \\pm (?:\\mathbf\{)?(?P<sd>[\d.]+)\}?\$")


def table_rows(tex: str) -> dict[str, list[str]]:
    body = tex.split(r"\midrule")[1].split(r"\bottomrule")[0]
    rows = {}
    for line in body.strip().splitlines():
        cells = [c.strip() for c in line.removesuffix(r"\\").split(" & ")]
        rows[cells[0]] = cells[1:]
    return rows


def compile_latex(tex: Path, tmp_path: Path) -> subprocess.CompletedProcess:
    """A minimal document \\input-ing one table, as results.tex, compiled in ``tmp_path``."""
    return compile_together({"results.tex": tex}, tmp_path)


def table_blocks(tex: str) -> dict[str, dict[str, list[str]]]:
    """The rows of a table with one block per setting, by its name in its heading (the engine's,
    the fitness's, or both)."""
    body = tex.split(r"\midrule", 1)[1].split(r"\bottomrule")[0]
    blocks: dict[str, dict[str, list[str]]] = {}
    for line in body.strip().splitlines():
        heading = re.match(r"\\multicolumn\{\d+\}\{l\}\{\\textbf\{([^}]+)\}", line)
        if heading:
            rows = blocks.setdefault(heading[1], {})
        elif line != r"\midrule":
            cells = [c.strip() for c in line.removesuffix(r"\\").split(" & ")]
            rows[cells[0]] = cells[1:]
    return blocks


def compile_together(tex: dict[str, Path], folder: Path) -> subprocess.CompletedProcess:
    """One document \\input-ing each table, compiled with pdflatex in ``folder``."""
    if shutil.which("pdflatex") is None:
        pytest.fail(f"pdflatex is missing; the project needs it: apt-get install {LATEX_PACKAGES}")
    for name, path in tex.items():
        shutil.copy(path, folder / name)
    inputs = "".join(f"\\input{{{name}}}\n" for name in tex)
    (folder / "doc.tex").write_text(
        "\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n"
        f"{inputs}\\end{{document}}\n"
    )
    return subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=120,
    )
