"""The longest modules, functions and workflow files of the project, against its limits.

    python tests/support/sizes.py src workflow Snakefile [--most 10]

Each root is a folder or a file. Prints the longest ``--most`` Python modules by lines, their
functions by lines (decorators and docstring included), and the Snakemake files (``*.smk``, a
``Snakefile``) by lines; marks those over the limits (400 lines a module, 60 a function, 400 a
workflow file) and exits 1 if any is over.
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

MODULE_LIMIT = 400
FUNCTION_LIMIT = 60
WORKFLOW_LIMIT = 400  # a Snakemake file declares rules; the logic they call is the package's


def functions(path: Path) -> list[tuple[int, str]]:
    """(lines, qualified name) of every function and method of a module."""
    tree = ast.parse(path.read_text())
    found = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                start = min([child.lineno, *(d.lineno for d in child.decorator_list)])
                found.append((child.end_lineno - start + 1, f"{prefix}{child.name}"))
                visit(child, f"{prefix}{child.name}.")
            elif isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.")

    visit(tree, "")
    return found


def files_of(roots: list[Path], matches) -> list[Path]:
    """The files under (or among) ``roots`` whose path ``matches``, sorted."""
    found = set()
    for root in roots:
        found.update(p for p in ([root] if root.is_file() else root.rglob("*")) if matches(p))
    return sorted(found)


def is_workflow_file(path: Path) -> bool:
    return path.is_file() and (path.suffix == ".smk" or path.name == "Snakefile")


def lines(path: Path) -> int:
    return len(path.read_text().splitlines())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("roots", type=Path, nargs="+")
    parser.add_argument("--most", type=int, default=10)
    args = parser.parse_args(argv)
    paths = files_of(args.roots, lambda p: p.is_file() and p.suffix == ".py")
    modules = sorted(((lines(p), str(p)) for p in paths), reverse=True)
    funcs = sorted(((n, f"{p}:{name}") for p in paths for n, name in functions(p)), reverse=True)
    smk = sorted(((lines(p), str(p)) for p in files_of(args.roots, is_workflow_file)), reverse=True)
    over = 0
    for title, rows, limit in (
        ("modules", modules, MODULE_LIMIT),
        ("functions", funcs, FUNCTION_LIMIT),
        ("workflow files", smk, WORKFLOW_LIMIT),
    ):
        if not rows:
            continue
        print(f"longest {title} (limit {limit} lines):")
        for n, name in rows[: args.most]:
            print(f"  {n:5d}  {name}{'  OVER' if n > limit else ''}")
        over += sum(n > limit for n, _ in rows)
    print(f"{over} over the limits")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
