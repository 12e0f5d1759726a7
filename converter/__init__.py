"""`convert`: an s-expression over the primitive set to a Python controller module."""

from converter.errors import ConvertError
from converter.module import convert_text, render_module
from converter.parsing import parse
from converter.tree import Node, to_sexpr

__all__ = ["ConvertError", "Node", "convert_text", "parse", "render_module", "to_sexpr"]
