"""Every public function and class documents its arguments and its errors.

The public API is what ``decoupling.__all__`` (the library) and
``decoupling_book.__all__`` (the book's own code) reach: the top-level
functions, and the functions and classes of each module's ``__all__``
(``functools.lru_cache`` wrappers count as functions). Each must have a
numpydoc docstring with

* a ``Parameters`` section that names every argument of its signature
  (``*args``/``**kwargs`` with their stars; grouped names such as
  ``la, ha : float`` count), if it takes any;
* a ``Raises`` section whose entries are exception classes (builtins or
  dotted paths such as ``dataclasses.FrozenInstanceError``), or ``None``
  for a function that takes no input and raises nothing of its own.

The sections are the ones sphinx's napoleon renders on the API page
(``book/api.md``): a title line underlined with dashes of its length.
"""
from __future__ import annotations

import builtins
import importlib
import inspect
import re

import pytest

import decoupling
import decoupling_book


def public_api():
    """``[(dotted name, object)]`` of every public function and class."""
    out = []
    mods = [(n, getattr(decoupling, n)) for n in decoupling.__all__]
    mods += [(n, importlib.import_module(f"decoupling_book.{n}"))
             for n in decoupling_book.__all__]
    for modname, mod in mods:
        if inspect.ismodule(mod):
            objs = [(f"{modname}.{n}", getattr(mod, n))
                    for n in getattr(mod, "__all__", [])]
        else:
            objs = [(modname, mod)]
        for name, obj in objs:
            if inspect.isclass(obj) or inspect.isfunction(inspect.unwrap(obj)):
                out.append((name, obj))
    return out


API = public_api()


def sections(doc: str) -> dict:
    """numpydoc sections of a docstring: title -> list of its lines."""
    lines = doc.splitlines()
    out, cur = {}, None
    i = 0
    while i < len(lines):
        line = lines[i]
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        title = line.strip()
        if (title and not line.startswith(" ") and re.fullmatch(r"-+", nxt.strip())
                and len(nxt.strip()) == len(title)):
            cur = title
            out[cur] = []
            i += 2
            continue
        if cur is not None:
            out[cur].append(line)
        i += 1
    return out


def entries(lines) -> list:
    """The unindented (name or type) lines of a section."""
    return [line for line in lines if line.strip() and not line.startswith(" ")]


def arguments(obj) -> list | None:
    """Argument names as the docstring writes them, or None if unknown."""
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):       # e.g. a dict subclass
        return None
    names = []
    for p in sig.parameters.values():
        if p.name == "self" or p.name.startswith("_"):
            continue                       # private fields (dataclass caches)
        star = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
        names.append(star + p.name)
    return names


def exception_class(name: str):
    if "." in name:
        module, _, attr = name.rpartition(".")
        try:
            return getattr(importlib.import_module(module), attr, None)
        except ImportError:
            return None
    return getattr(builtins, name, None)


def test_the_public_api_is_found():
    names = {n for n, _ in API}
    # functions, classes, NamedTuples, dataclasses, lru_cache wrappers
    assert {"freqresp", "evalfr", "plants.RigidBodyModel", "study.Study",
            "badinput.Case", "report.Agreement", "analytic.symbols",
            "plots.hz", "sweep.PlacementMap"} <= names
    assert len(API) > 100


def problems(name, obj) -> list:
    """What is missing from the docstring of ``obj`` (empty: nothing)."""
    doc = inspect.getdoc(obj)
    if not doc:
        return [f"{name} has no docstring"]
    out = []
    sec = sections(doc)
    args = arguments(obj)
    if args is None or args:
        if "Parameters" not in sec:
            out.append(f"{name} takes arguments but has no Parameters section")
        else:
            documented = set()
            for line in entries(sec["Parameters"]):
                head = line.split(" : ")[0]
                documented |= {v.strip() for v in head.split(",")}
            missing = [a for a in args or [] if a not in documented]
            if missing:
                out.append(f"{name}: arguments {missing} are not in Parameters")
    if "Raises" not in sec:
        return out + [f"{name} has no Raises section"]
    body = sec["Raises"]
    raised = entries(body)
    if not raised:
        out.append(f"{name}: empty Raises section")
    for line in raised:
        for exc in (v.strip() for v in line.split(",")):
            if exc == "None":
                if args != []:
                    out.append(f"{name}: 'None' in Raises is only for "
                               "functions without arguments")
                continue
            cls = exception_class(exc)
            if not (isinstance(cls, type) and issubclass(cls, BaseException)):
                out.append(f"{name}: Raises entry {exc!r} is not an exception "
                           "class")
        i = body.index(line)
        if not (i + 1 < len(body) and body[i + 1].startswith(" ")):
            out.append(f"{name}: Raises entry {line!r} says not when")
    return out


@pytest.mark.parametrize("name, obj", API, ids=[n for n, _ in API])
def test_docstring_has_parameters_and_raises(name, obj):
    assert problems(name, obj) == []


def _undocumented(x, y=1):
    """No sections at all."""


def _bad_raises(x):
    """Wrong entries.

    Parameters
    ----------
    x : float

    Raises
    ------
    ValueErrror
        Typo.
    TypeError
    """


def _nothing_raised():
    """Takes nothing.

    Raises
    ------
    None
        It takes no input.
    """


def test_the_checker_catches_what_it_should():
    assert problems("u", _undocumented) == [
        "u takes arguments but has no Parameters section", "u has no Raises section"]
    found = problems("b", _bad_raises)
    assert any("'ValueErrror' is not an exception class" in m for m in found)
    assert any("'TypeError' says not when" in m for m in found)
    assert problems("n", _nothing_raised) == []
    assert problems("n", lambda x: None) == ["n has no docstring"]
