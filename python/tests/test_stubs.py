"""The .pyi stubs that editors read give the same keyword defaults as the C++ option structs."""
import ast
import os
import re

import pytest

import monosl

STUBS = os.path.dirname(monosl.__file__)


def stub_defaults(module, function):
    tree = ast.parse(open(os.path.join(STUBS, module + ".pyi")).read())
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef) and node.name == function:
            node = next(n for n in node.body if isinstance(n, ast.FunctionDef) and n.name == "__init__")
        if isinstance(node, ast.FunctionDef) and (node.name == function or function[0].isupper()):
            args = node.args
            return {a.arg: ast.literal_eval(d) for a, d in zip(args.kwonlyargs, args.kw_defaults) if d is not None}
    raise AssertionError(f"{function} not in {module}.pyi")


def doc_defaults(doc):
    return {m.group(1): ast.literal_eval(m.group(2)) for m in re.finditer(r"^\s+(\w+)=(.+?): ", doc, re.M)}


@pytest.mark.parametrize("module, function, native", [
    ("stripes", "extract", monosl.stripes.extract),
    ("gapflush", "measure", monosl.gapflush.measure),
    ("circles", "detect", monosl.circles.detect),
    ("track", "Tracker", monosl.track.Tracker.__init__),
])
def test_stub_defaults_are_the_cpp_defaults(module, function, native):
    from_cpp = doc_defaults(native.__doc__)
    from_stub = stub_defaults(module, function)
    assert from_cpp, "the docstring lists the options"
    for name, value in from_cpp.items():
        if name == "stripes":
            continue
        assert from_stub.get(name, "missing") == value, name
