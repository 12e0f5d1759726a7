"""Tree to Python module: the generated code in templates/controller.py.tmpl."""

from __future__ import annotations

import importlib.resources
from string import Template

from converter.codegen import Code, generate
from converter.parsing import parse_trees
from converter.tree import Node, to_sexpr

BODY_INDENT = " " * 8  # inside `def control(s):` and `with np.errstate(...):`
ROLE_INDENT = " " * 12  # inside `if role == k:` there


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


def render_roles_module(roots: list[Node]) -> str:
    """The module of a multi-tree individual: program k for the vehicles of role k."""
    codes = [generate(root) for root in roots]
    template = importlib.resources.files("templates").joinpath("controller_roles.py.tmpl")
    functions = sorted({f for code in codes for f in code.functions}, key=str.lower)
    terminals = tuple(dict.fromkeys(t for code in codes for t in code.terminals))
    programs = "".join(
        f"PROGRAM_{role} = {_program(code)}\nRESULT_{role} = {code.answer!r}\n"
        for role, code in enumerate(codes)
    )
    pairs = ", ".join(f"(PROGRAM_{role}, RESULT_{role})" for role in range(len(codes)))
    body: list[str] = []
    for role, code in enumerate(codes):
        body.append(f"{BODY_INDENT}{'if' if role == 0 else 'elif'} role == {role}:")
        body += [ROLE_INDENT + line for line in _body(code)]
    last = len(codes) - 1
    body.append(f'{BODY_INDENT}raise ValueError(f"role: expected 0 … {last}, got {{role!r}}")')
    return Template(template.read_text()).substitute(
        imports=_import_lines(functions),
        roles=len(codes),
        sexprs="(\n" + "".join(f"    {to_sexpr(root)!r},\n" for root in roots) + ")",
        terminals=repr(terminals),
        programs=programs + f"PROGRAMS = ({pairs})",
        body="\n".join(body),
    )


def convert_text(text: str, source: str = "<string>") -> str:
    """The controller module's source for the individual ``text`` (one s-expression, or
    ECJ's printed form of one or more trees); ConvertError if bad.

    ``source`` names the input in error messages (a path, or ``<stdin>``).
    """
    roots = parse_trees(text, source)
    return render_module(roots[0]) if len(roots) == 1 else render_roles_module(roots)


def _imports(code: Code) -> str:
    return _import_lines(code.functions)


def _import_lines(functions: tuple[str, ...] | list[str]) -> str:
    imports = "import numpy as np"
    if functions:
        imports += "\n\nfrom primitives.vector import " + ", ".join(functions)
    return imports


def _program(code: Code) -> str:
    if not code.program:
        return "()"
    return "(\n" + "".join(f"    {row!r},\n" for row in code.program) + ")"


def _body(code: Code) -> list[str]:
    if not code.lines:  # a lone terminal: a copy, so the caller may change what it gets
        return [f"return np.array({code.result}, dtype=float)"]
    return [*code.lines, f"return {code.result}"]
