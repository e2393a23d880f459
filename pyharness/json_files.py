"""Reading a JSON document from a file, the one way every file reader of the harness does it
(missions, campaigns, vehicles): whatever the bytes, the answer is the document or
:class:`Unreadable` naming where and why, never another exception (issue 25).

Rules on top of JSON (RFC 8259), each because a document breaking it broke a reader:

* at most :data:`SIZE_MAX` bytes (the formats need a few kB; a 645 MB mission of 17 million
  waypoints, made by the fuzz, took the reader minutes and gigabytes before its first rule);
* UTF-8 only (a BOM is JSON's "unexpected" error);
* no key given twice in an object (json keeps the last silently, and the first was meant);
* no lone surrogate in a string or key (``"\\ud800"`` is valid JSON text but no Unicode: the
  report that prints it, the file system that is given it as a path, fail);
* nested at most :data:`DEPTH_MAX` levels (the formats need a few; Python's own recursion,
  the copies and messages of a deeper document, fail near 1000);
* an integer of more digits than Python converts from text (4300, ``sys.int_info``) reads as an
  infinite :class:`HugeInteger`, which every number check refuses as not finite.

Also here: :func:`one_line`, the field and rule of a message made one line, and :func:`kind`,
what a value is for "must be X, not Y" messages.
"""

from __future__ import annotations

import json
import math
import re
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Optional, Union

DEPTH_MAX = 64
"""Deepest nesting of arrays and objects a document may have."""
SIZE_MAX = 16 * 1024 * 1024
"""Largest document, bytes of the file (characters of a text): reading it takes a few
seconds at most."""
DIGITS_MAX = 4300
"""Longest integer read as an int: Python's default limit on int-from-text (3.11+), applied
on every version, since the conversion's time grows with the square of the digits."""


class Unreadable(ValueError):
    """A file's text is no document: @p field where (``(file)``, ``line 3 column 5``, a JSON
    path), @p rule why. Each reader turns it into its own error, with its file."""

    def __init__(self, field: str, rule: str) -> None:
        field = one_line(field)  # a key of the file may hold anything
        super().__init__(f"{field}: {rule}")
        self.field = field
        self.rule = rule


class HugeInteger(float):
    """An integer literal of more than :data:`DIGITS_MAX` digits: infinite as a number, its
    size as its repr (so that "must be a finite number, not ..." says what the file held)."""

    digits: int = 0

    def __repr__(self) -> str:
        return f"an integer of {self.digits} digits"


class Object(dict[str, Any]):
    """A JSON object that remembers keys given twice (json keeps the last silently)."""

    duplicates: tuple[str, ...] = ()


def object_pairs(pairs: list[tuple[str, Any]]) -> Object:
    """``json.loads(..., object_pairs_hook=object_pairs)``: objects that know their repeats."""
    obj = Object(pairs)
    if len(obj) == len(pairs):  # the usual case, at C speed
        return obj
    seen: set[str] = set()
    repeated: list[str] = []
    for key, _ in pairs:
        (repeated.append if key in seen else seen.add)(key)
    obj.duplicates = tuple(repeated)
    return obj


_INT_LIMIT = hasattr(sys, "get_int_max_str_digits")
"""Python 3.11+: int() of a long text raises (then :func:`_integer` reads it); before, it
takes a time square in the digits, so every integer goes through :func:`_integer`."""


def _integer(text: str) -> Union[int, float]:
    digits = len(text.lstrip("-"))
    if digits <= DIGITS_MAX:
        return int(text)
    huge = HugeInteger(-math.inf if text.startswith("-") else math.inf)
    huge.digits = digits
    return huge


# ---- messages ----------------------------------------------------------------------------------
class FileRuleError(ValueError):
    """A file breaks a rule: ``str()`` is one line ``"FILE: FIELD: RULE"``, the parts kept as
    attributes. The readers' own errors (mission, campaign, vehicle) are its kinds."""

    def __init__(self, file: str, field_path: str, rule: str) -> None:
        # one line whatever the file held: a key or value may carry a line break
        file, field_path, rule = one_line(file), one_line(field_path), one_line(rule)
        super().__init__(f"{file}: {field_path}: {rule}")
        self.file = file
        self.field = field_path
        self.rule = rule


def one_line(text: str) -> str:
    """@p text with every character that is not printable (line breaks and separators,
    control characters, lone surrogates) written as its escape: a message stays one line."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


def number_text(value: Any) -> str:
    """A number for a message; an integer too long to read as its size."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10 ** 30:
        return f"an integer of {len(str(abs(value)))} digits"
    return repr(value)


def kind(value: Any) -> str:
    """What a JSON value is, for "must be X, not Y" messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return f"a string ({value!r})" if len(value) <= 40 else "a string"
    if isinstance(value, Mapping):
        return "an object"
    if isinstance(value, (list, tuple)):
        return "an array"
    return type(value).__name__


def key_path(prefix: str, key: str) -> str:
    """The JSON path of @p key inside the object at @p prefix ("" at the top level); a key
    that would read as a path or as nothing (empty, with a dot, a bracket, a quote, a colon or
    a space) is quoted."""
    plain = key and not any(c in key for c in '.[]":') and not any(c.isspace() for c in key)
    name = key if plain else json.dumps(key, ensure_ascii=False)
    return f"{prefix}.{name}" if prefix else name


# ---- the tree ----------------------------------------------------------------------------------
_SURROGATE_ESCAPE = re.compile(r"\\u[dD][89a-fA-F]")
"""Where a lone surrogate can come from: a strict UTF-8 decode lets none through, so only a
``\\uD800``-``\\uDFFF`` escape makes one (a text without any needs no look at its strings)."""

Trail = Optional[tuple[Any, Union[str, int]]]
"""The way to a value: (the parent's trail, the key or index), None at the top level; built
as the walk goes, turned into a path only for a refusal."""


def _path(trail: Trail) -> str:
    steps: list[Union[str, int]] = []
    while trail is not None:
        trail, step = trail
        steps.append(step)
    where = ""
    for step in reversed(steps):
        where = f"{where}[{step}]" if isinstance(step, int) else key_path(where, step)
    return where or "(top level)"


def _lone_surrogate(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


def _surrogate(text: str, trail: Trail, what: str) -> None:
    if _lone_surrogate(text):
        raise Unreadable(_path(trail), "not valid Unicode: a lone surrogate (\\ud800-\\udfff) "
                         f"in the {what}")


def check_tree(document: Any, strings: bool = True) -> None:
    """Raises :class:`Unreadable` at the first place (document order) of @p document that
    breaks a rule of the module doc: too deep, a key given twice, a lone surrogate (looked
    for only with @p strings). Iterative, so that a deep document needs no deep stack, and
    building no path but the refused one, so that a long document stays fast."""
    if strings and isinstance(document, str):
        _surrogate(document, None, "string")
    stack: list[tuple[Any, int, Trail]] = [(document, 0, None)]
    while stack:
        value, depth, trail = stack.pop()
        if depth >= DEPTH_MAX:
            raise Unreadable(_path(trail), f"nested more than {DEPTH_MAX} levels deep (the "
                             "format needs a few)")
        if isinstance(value, dict):
            for key in getattr(value, "duplicates", ())[:1]:
                raise Unreadable(_path((trail, key)), "field given twice")
            items: Any = value.items()
        else:
            items = enumerate(value)
        children: list[tuple[Any, int, Trail]] = []
        for step, item in items:
            if strings:
                if isinstance(step, str):
                    _surrogate(step, (trail, step), "key")
                if isinstance(item, str):
                    _surrogate(item, (trail, step), "string")
            if isinstance(item, (dict, list)):
                children.append((item, depth + 1, (trail, step)))
        stack.extend(reversed(children))


_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")
_INNERMOST = re.compile(r"\[\]|\{\}")


def _deeper_than(text: str, levels: int) -> bool:
    """The valid JSON @p text nests more than @p levels arrays and objects: its brackets
    (strings taken out) peeled a level at a time, each pass at C speed."""
    brackets = _NOT_BRACKET.sub("", _STRING.sub("", text))
    for _ in range(levels):
        brackets = _INNERMOST.sub("", brackets)
        if not brackets:
            return False
    return bool(brackets)


_too_large = (f"larger than {SIZE_MAX // (1024 * 1024)} MiB (a mission, campaign or vehicle "
              "file needs a few kB)")


def parse(text: str) -> Any:
    """The document of JSON @p text (objects as :class:`Object`); :class:`Unreadable` if it is
    not JSON or breaks a rule of the module doc. The tree is walked (in Python) only when the
    text can break one: a key given twice, a surrogate escape, deep brackets."""
    if len(text) > SIZE_MAX:
        raise Unreadable("(top level)", _too_large)
    twice: list[bool] = []

    def hook(pairs: list[tuple[str, Any]]) -> Object:
        obj = object_pairs(pairs)
        if obj.duplicates:
            twice.append(True)
        return obj

    try:
        try:  # Python's own int() first (3.11+ refuses the long ones: they are rare)
            document = json.loads(text, object_pairs_hook=hook,
                                  parse_int=None if _INT_LIMIT else _integer)
        except ValueError as exc:
            if isinstance(exc, json.JSONDecodeError):
                raise
            document = json.loads(text, object_pairs_hook=hook, parse_int=_integer)
    except json.JSONDecodeError as exc:
        raise Unreadable(f"line {exc.lineno} column {exc.colno}",
                         f"not valid JSON: {exc.msg}") from None
    except RecursionError:
        raise Unreadable("(top level)", f"nested more than {DEPTH_MAX} levels deep (the "
                         "format needs a few)") from None
    surrogates = _SURROGATE_ESCAPE.search(text) is not None
    if twice or surrogates or _deeper_than(text, DEPTH_MAX):
        check_tree(document, strings=surrogates)
    return document


def read(path: Union[str, Path]) -> Any:
    """The document in file @p path. A missing file raises FileNotFoundError (each reader says
    what it looked for); one that cannot be read, is not UTF-8 or not a document raises
    :class:`Unreadable`."""
    try:
        with Path(path).open("rb") as stream:
            data = stream.read(SIZE_MAX + 1)  # no more: a huge file is refused unread
    except FileNotFoundError:
        raise
    except (OSError, ValueError) as exc:  # a folder, no permission, a NUL in the name
        raise Unreadable("(file)", f"cannot be read: {exc}") from None
    if len(data) > SIZE_MAX:
        raise Unreadable("(file)", _too_large)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise Unreadable("(file)", f"cannot be read: {exc}") from None
    return parse(text)
