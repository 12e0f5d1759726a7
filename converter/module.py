"""Tree to Python module: the generated code in templates/controller.py.tmpl."""

from __future__ import annotations

import importlib.resources
from string import Template

from converter.codegen import Code, generate
from converter.parsing import parse
from converter.tree import Node, to_sexpr

BODY_INDENT = " " * 8  # inside `def control(s):` and `with np.errstate(...):`


def render_module(root: Node) -> str:
    """The controller module's source for the program ``root``."""
    code = generate(root)  # checks every name against the primitive set first
    template = importlib.resources.files("templates").joinpath("controller.py.tmpl")
    return Template(template.read_text()).substitute(
        imports=_imports(code),
        sexpr=repr(to_sexpr(root)),
        terminals=repr(code.terminals),
        program=_program(code),
        answer=repr(code.answer),
        body="\n".join(BODY_INDENT + line for line in _body(code)),
    )


def convert_text(text: str, source: str = "<string>") -> str:
    """The controller module's source for the s-expression ``text``; ConvertError if bad.

    ``source`` names the input in error messages (a path, or ``<stdin>``).
    """
    return render_module(parse(text, source))


def _imports(code: Code) -> str:
    imports = "import numpy as np"
    if code.functions:
        imports += "\n\nfrom primitives.vector import " + ", ".join(code.functions)
    return imports


def _program(code: Code) -> str:
    if not code.program:
        return "()"
    return "(\n" + "".join(f"    {row!r},\n" for row in code.program) + ")"


def _body(code: Code) -> list[str]:
    if not code.lines:  # a lone terminal: a copy, so the caller may change what it gets
        return [f"return np.array({code.result}, dtype=float)"]
    return [*code.lines, f"return {code.result}"]
