"""test_stubs.py: the type stubs shipped in the package match the module, signatures read as
Python types, and help() has a docstring for every class, function, method and property."""
import ast
import os
import pydoc
import re

import pytest

import taut

HERE = os.path.dirname(os.path.abspath(__file__))
STUB = os.path.join(os.path.dirname(taut.__file__), "__init__.pyi")
SOURCE_STUB = os.path.normpath(os.path.join(HERE, "..", "taut", "__init__.pyi"))


def stub_tree():
    with open(STUB, encoding="utf-8") as f:
        return ast.parse(f.read())


def runtime_signature(func, name):
    """The signature pybind11 wrote on the docstring's first line, parsed as a def."""
    first = func.__doc__.splitlines()[0]
    assert first.startswith(name + "("), first
    return ast.parse("def " + first + ": ...").body[0].args


def params(args, drop_self):
    """(positional names, keyword-only names, {name: default source}) of an ast.arguments."""
    pos = [a.arg for a in args.posonlyargs + args.args]
    if drop_self and pos and pos[0] == "self":
        pos = pos[1:]
    kw = [a.arg for a in args.kwonlyargs]
    defaults = {}
    for a, d in zip((args.posonlyargs + args.args)[-len(args.defaults):] if args.defaults else [],
                    args.defaults):
        defaults[a.arg] = d
    for a, d in zip(args.kwonlyargs, args.kw_defaults):
        if d is not None:
            defaults[a.arg] = d
    return pos, kw, {k: ast.literal_eval(v) for k, v in defaults.items()}


def public_classes():
    return [getattr(taut, n) for n in taut.__all__ if isinstance(getattr(taut, n), type)]


def test_the_stub_is_shipped_beside_the_module():
    assert os.path.exists(STUB), "__init__.pyi is not in the package"
    assert os.path.exists(os.path.join(os.path.dirname(taut.__file__), "py.typed"))
    if os.path.exists(SOURCE_STUB):
        with open(SOURCE_STUB, encoding="utf-8") as a, open(STUB, encoding="utf-8") as b:
            assert a.read() == b.read(), "the installed stub differs from python/taut"


def test_the_stub_names_everything_the_module_exports():
    tree = stub_tree()
    top = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    top |= {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign)}
    assert top == set(taut.__all__)


@pytest.mark.parametrize("cls", public_classes(), ids=lambda c: c.__name__)
def test_each_class_in_the_stub_has_the_members_of_the_module(cls):
    node = next(n for n in stub_tree().body if isinstance(n, ast.ClassDef) and n.name == cls.__name__)
    in_stub = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
    if cls is taut.InputError:
        return
    runtime = {n for n in vars(cls) if not n.startswith("_")}
    assert {n for n in in_stub if not n.startswith("_")} == runtime
    for dunder in (n for n in in_stub if n.startswith("__")):
        assert dunder in vars(cls), "%s.%s is in the stub only" % (cls.__name__, dunder)
    for extra in ("__len__", "__getitem__", "__iter__", "__array__", "__init__"):
        if extra in vars(cls) and extra != "__init__":
            assert extra in in_stub, "%s.%s is missing from the stub" % (cls.__name__, extra)


def stub_functions():
    """(runtime object, its name, its stub def, is a method) for every function and method."""
    out = []
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            out.append((getattr(taut, node.name), node.name, node, False))
        elif isinstance(node, ast.ClassDef) and node.name != "InputError":
            cls = getattr(taut, node.name)
            for f in node.body:
                is_property = any(isinstance(d, ast.Name) and d.id == "property"
                                  for d in f.decorator_list)
                overload = any(isinstance(d, ast.Name) and d.id == "overload"
                               for d in f.decorator_list)
                if isinstance(f, ast.FunctionDef) and not is_property and not overload:
                    out.append((getattr(cls, f.name), node.name + "." + f.name, f, True))
    return out


@pytest.mark.parametrize("func,name,node,method", stub_functions(), ids=lambda v: v
                         if isinstance(v, str) else "")
def test_stub_signatures_match_the_module(func, name, node, method):
    runtime = runtime_signature(func, name.split(".")[-1])
    want = params(runtime, drop_self=method)
    got = params(node.args, drop_self=method)
    assert got == want, "%s: stub %r, module %r" % (name, got, want)


def test_signatures_read_as_python_types():
    doc = taut.Graph.find_paths.__doc__.splitlines()[0]
    assert "start: tuple[float, float]" in doc
    assert "cancel: threading.Event | None = None" in doc
    assert "avoid: Sequence[tuple[float, float, float, float]] = ()" in doc
    assert "-> taut.Result" in doc
    text = pydoc.render_doc(taut, renderer=pydoc.plaintext)
    assert not re.search(r":\s*handle\b", text) and "taut._taut." not in text


def test_help_has_a_docstring_for_everything():
    missing = []
    for name in taut.__all__:
        obj = getattr(taut, name)
        if name == "__version__":
            continue
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if isinstance(obj, type) and obj is not taut.InputError:
            for member, value in vars(obj).items():
                if member.startswith("_") and member not in ("__init__", "__len__", "__getitem__",
                                                             "__iter__", "__array__"):
                    continue
                if member == "__init__" and not hasattr(value, "__func__") and \
                        "Initialize self" in (value.__doc__ or ""):
                    continue  # made by the module only: no constructor of its own
                doc = (getattr(value, "__doc__", "") or "").strip()
                # pybind11 puts the signature first: a docstring needs more than that.
                if isinstance(value, property):
                    body = doc
                else:
                    body = "\n".join(doc.splitlines()[1:]).strip()
                if not body:
                    missing.append(name + "." + member)
    assert not missing, "no docstring: " + ", ".join(missing)


def test_classes_belong_to_the_package():
    for cls in public_classes():
        assert cls.__module__ == "taut", cls
    assert repr(taut.Map).startswith("<class 'taut.Map'")
