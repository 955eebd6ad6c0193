"""The longest modules and functions of a tree of Python files, against the project's limits.

    python tests/support/sizes.py src [--most 10]

Prints the modules over ``--most`` by lines and the functions by lines (decorators and
docstring included), marks those over the limits (400 lines a module, 60 a function) and exits
1 if any is over.
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

MODULE_LIMIT = 400
FUNCTION_LIMIT = 60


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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", type=Path)
    parser.add_argument("--most", type=int, default=10)
    args = parser.parse_args(argv)
    paths = sorted(args.root.rglob("*.py"))
    modules = sorted(((len(p.read_text().splitlines()), str(p)) for p in paths), reverse=True)
    funcs = sorted(((n, f"{p}:{name}") for p in paths for n, name in functions(p)), reverse=True)
    over = 0
    for title, rows, limit in (
        ("modules", modules, MODULE_LIMIT),
        ("functions", funcs, FUNCTION_LIMIT),
    ):
        print(f"longest {title} (limit {limit} lines):")
        for n, name in rows[: args.most]:
            print(f"  {n:5d}  {name}{'  OVER' if n > limit else ''}")
        over += sum(n > limit for n, _ in rows)
    print(f"{over} over the limits")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
