"""Stage 2a — schema validation: JSON Schema (draft 2020-12) errors as line-precise diagnostics.

`schemas/robot.schema.json` is the single source of truth for the format: types, enums,
bounds, conditionals and defaults. This module turns jsonschema's errors into messages a
robot integrator can act on, and fills the schema's defaults into validated data. A key that
was removed from the format is named under `x-retired` of its mapping with the message that
says how to rewrite it.
"""

from __future__ import annotations

import difflib
import json
import math
import re
from collections.abc import Hashable, Iterator, Mapping
from functools import cache
from typing import Any

import jsonschema

from generator.base.diagnostics import Diagnostic, Mark
from generator.base.resources import resource
from generator.source import schema_verdicts
from generator.source.load import PathKey, SourceDoc, dotted

SCHEMA_FILE = resource("schemas") / "robot.schema.json"

_JSON_TYPES = {
    dict: "a mapping",
    list: "a list",
    str: "a string",
    bool: "a boolean",
    int: "an integer",
    float: "a number",
}
_PATTERN_HINTS = {
    "^[a-z][a-z0-9]*(_[a-z0-9]+)*$": "must be lower snake_case (letters, digits, single "
    "underscores), starting with a letter, e.g. my_robot",
    "^[A-Za-z][A-Za-z0-9_]*$": "must start with a letter and contain only letters, digits and "
    "underscores",
    "^[A-Za-z_][A-Za-z0-9_]*$": "must be an identifier (letters, digits, underscores)",
    "^[a-z][a-z0-9_]*$": "must be a ROS package name (lower case letters, digits, underscores)",
}


@cache
def schema() -> dict[str, Any]:
    with SCHEMA_FILE.open(encoding="utf-8") as f:
        loaded: dict[str, Any] = json.load(f)
    return loaded


@cache
def _ecma_regex(pattern: str) -> re.Pattern[str]:
    """`pattern` with ECMA-262 semantics of `$` (JSON Schema's regex dialect).

    Python's `$` also matches before a final newline, so `re.search("^[a-z]+$", "abc\\n")`
    succeeds and a name with a trailing newline would pass every pattern of the schema.
    An unescaped `$` outside a character class becomes `\\Z` (the very end).
    """
    out, i, in_class = [], 0, False
    while i < len(pattern):
        char = pattern[i]
        if char == "\\":
            out.append(pattern[i:i + 2])
            i += 2
            continue
        if in_class:
            in_class = char != "]"
        elif char == "[":
            in_class = True
        elif char == "$":
            char = r"\Z"
        out.append(char)
        i += 1
    return re.compile("".join(out))


def _pattern(validator: Any, pattern: str, instance: Any, _schema: Any) \
        -> Iterator[jsonschema.ValidationError]:
    if validator.is_type(instance, "string") and not _ecma_regex(pattern).search(instance):
        yield jsonschema.ValidationError(f"{instance!r} does not match {pattern!r}")


def _canonical(value: Any) -> Hashable:
    """A hashable key equal for JSON-equal values (1 == 1.0, but true != 1)."""
    if isinstance(value, bool) or value is None:
        return ("literal", value)
    if isinstance(value, int | float):
        return ("number", value)
    if isinstance(value, str):
        return ("string", value)
    if isinstance(value, list):
        return ("list", tuple(_canonical(v) for v in value))
    if isinstance(value, dict):
        return ("map", frozenset((k, _canonical(v)) for k, v in value.items()))
    return ("other", repr(value))


def _unique_items(validator: Any, unique: bool, instance: Any, _schema: Any) \
        -> Iterator[jsonschema.ValidationError]:
    """uniqueItems in linear time (jsonschema falls back to comparing every pair when the
    items do not sort, e.g. numbers mixed with strings: minutes for a long list)."""
    if unique and validator.is_type(instance, "array") and _first_duplicate(instance) >= 0:
        yield jsonschema.ValidationError("has non-unique elements")


_Validator = jsonschema.validators.extend(  # type: ignore[no-untyped-call]
    jsonschema.Draft202012Validator, {"pattern": _pattern, "uniqueItems": _unique_items})
# The same, keeping the verdicts of the values found valid (schema_verdicts).
_KeepingValidator = jsonschema.validators.extend(  # type: ignore[no-untyped-call]
    _Validator, {"properties": schema_verdicts.properties})


@cache
def _validator() -> Any:
    jsonschema.Draft202012Validator.check_schema(schema())
    keeping = schema_verdicts.applies(schema())
    return (_KeepingValidator if keeping else _Validator)(schema())


def warm() -> None:
    """Build the validator now (pipeline.warm, before forking workers)."""
    _validator()


def validate(doc: SourceDoc) -> list[Diagnostic]:
    """All schema violations of `doc`, one diagnostic each, in source order."""
    if not isinstance(doc.data, dict):
        got = "an empty file" if doc.data is None else _describe(doc.data)
        return [Diagnostic(doc.file, doc.mark(()), "", f"the description must be a mapping of "
                           f"keys (schema_version, name, urdf, ...), got {got}; "
                           "start from an example in robots/")]
    found: dict[tuple[str, str], tuple[str, Diagnostic]] = {}
    for error in _validator().iter_errors(doc.data):
        for kind, diag in _translate(doc, error):
            found.setdefault((diag.path, diag.message), (kind, diag))
    return sorted(_prune(list(found.values())), key=lambda d: (d.mark, d.path))


def _prune(found: list[tuple[str, Diagnostic]]) -> list[Diagnostic]:
    """Drop errors that only follow from a more direct one, so each mistake is reported once.

    - A value of the wrong type also fails its bounds: keep only the type error.
    - Below a key that does not apply (`not`), nothing else matters: it is to be removed.
    - When wheels.drive is itself invalid, which keys apply to the drive is unknown.
    """
    typed = {d.path for kind, d in found if kind == "type"}
    removed = {d.path for kind, d in found if kind == "not"}
    bad_drive = any(d.path == "wheels.drive" for _, d in found)

    def below(path: str, parents: set[str]) -> bool:
        return any(path.startswith((p + ".", p + "[")) for p in parents)

    out = []
    for kind, d in found:
        if kind == "not" and bad_drive:
            continue
        if kind != "type" and d.path in typed:
            continue
        if kind != "not" and (d.path in removed or below(d.path, removed)):
            continue
        out.append(d)
    return out


def _describe(value: Any) -> str:
    if value is None:
        return "nothing (an empty value)"
    if isinstance(value, bool):
        return "true" if value else "false"
    kind = _JSON_TYPES.get(type(value), type(value).__name__)
    if isinstance(value, dict | list):
        return kind if value else f"an empty {kind.removeprefix('a ')}"
    shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
    return f"{kind} {shown}"


def _translate(
    doc: SourceDoc, error: jsonschema.ValidationError
) -> Iterator[tuple[str, Diagnostic]]:
    """(validator kind, diagnostic) pairs for one jsonschema error."""
    path: PathKey = tuple(error.absolute_path)
    where = dotted(path)
    kind = str(error.validator)
    value: Any = error.validator_value
    inst: Any = error.instance
    sub: dict[str, Any] = dict(error.schema) if isinstance(error.schema, Mapping) else {}

    def diag(message: str, mark: Mark | None = None, at: PathKey = path) -> tuple[str, Diagnostic]:
        return kind, Diagnostic(doc.file, mark or doc.mark(at), dotted(at), message)

    if "propertyNames" in error.relative_schema_path and isinstance(inst, str):
        # jsonschema reports a bad key as an error of the key's own schema, at the parent.
        at = (*path, inst)
        yield diag(f"{inst!r} is not allowed as a key here; {_key_hint(kind, value, inst)}",
                   doc.key_mark(at), at)
    elif kind == "additionalProperties" and isinstance(inst, dict):
        allowed = sorted(sub.get("properties", {}))
        retired = sub.get("x-retired", {})
        for key in sorted(set(inst) - set(allowed), key=lambda k: doc.key_mark((*path, k))):
            at = (*path, key)
            message = retired.get(key) or _unknown_key(key, allowed, where)
            yield diag(message, doc.key_mark(at), at)
    elif kind == "required" and isinstance(inst, dict):
        for key in value:
            if key not in inst:
                mark = doc.key_mark(path) if path else doc.mark(path)
                yield diag(f"missing required key {key!r}; add `{key}:` "
                           f"({_required_hint(doc, path, key, sub)})", mark)
    elif kind == "type":
        expected = value if isinstance(value, list) else [value]
        words = " or ".join(_type_word(t) for t in expected)
        yield diag(f"expected {words}, got {_describe(inst)}{_type_fix(expected, inst)}")
    elif kind == "enum":
        options = ", ".join(json.dumps(o) for o in value)
        near = _close(inst, [str(o) for o in value])
        yield diag(f"{json.dumps(inst)} is not one of {options}{near}")
    elif kind == "const":
        yield diag(f"must be {json.dumps(value)}, got {json.dumps(inst)}")
    elif kind == "not" and value == {}:
        drive = doc.get(("wheels", "drive"), "none")
        yield diag(f"{path[-1]!r} does not apply when wheels.drive is {drive!r}; remove it",
                   doc.key_mark(path))
    elif kind in _BOUNDS:
        yield diag(f"{inst} {_BOUNDS[kind]} {value}; use a value in range")
    elif kind == "uniqueItems" and isinstance(inst, list):
        index = max(_first_duplicate(inst), 0)
        at = (*path, index)
        yield diag(f"{inst[index]!r} is listed more than once; remove the repetition",
                   doc.mark(at), at)
    elif kind in _SIZES:
        yield diag(_SIZES[kind](inst, value))
    elif kind == "pattern":
        hint = _PATTERN_HINTS.get(value, f"must match the pattern {value}")
        yield diag(f"{json.dumps(inst)} {hint}")
    elif kind == "anyOf" and path[:2] == ("wheels", "joints"):
        yield diag(f"expected a joint name or a non-empty list of joint names, "
                   f"got {_describe(inst)}")
    else:
        yield diag(f"{error.message}; see the schema ({kind})")


def _type_fix(expected: list[str], inst: Any) -> str:
    """How to turn a value of the wrong type into the right one, when that is obvious."""
    if "string" in expected and isinstance(inst, bool | int | float):
        return "; quote it"
    if isinstance(inst, str) and "boolean" in expected and inst.lower() in ("true", "false"):
        return "; remove the quotes"
    if isinstance(inst, str) and {"number", "integer"} & set(expected):
        try:
            number = float(inst)
        except ValueError:
            return ""
        return "; remove the quotes" if math.isfinite(number) else ""
    return ""


def _required_hint(doc: SourceDoc, path: PathKey, key: str, sub: dict[str, Any]) -> str:
    """What the missing key is for: its schema description, or what the drive needs."""
    text = _prop_description(sub, key)
    if text != "see the schema":
        return text
    if path in (("wheels",), ("wheels", "joints")):
        needs = _drive_needs(doc.get(("wheels", "drive")))
        if needs:
            return needs
    return _prop_description(_subschema_at(path), key)


def _drive_needs(drive: Any) -> str:
    """What the schema says a description of `drive` must give ("" for none): the
    description of the drive's conditional part (generator/model/drives.py writes them)."""
    for part in schema()["properties"]["wheels"].get("allOf", []):
        if part["if"]["properties"].get("drive", {}).get("const", None) == drive:
            return str(part["then"].get("description", ""))
    return ""


def _subschema_at(path: PathKey) -> dict[str, Any]:
    """The (unconditional) schema of the value at `path`, or {} when there is none."""
    node: dict[str, Any] = schema()
    for part in path:
        props = node.get("properties", {})
        if isinstance(part, str) and part in props:
            node = props[part]
        elif isinstance(node.get("additionalProperties"), dict) and isinstance(part, str):
            node = node["additionalProperties"]
        elif isinstance(node.get("items"), dict) and isinstance(part, int):
            node = node["items"]
        else:
            return {}
    return node


def _key_hint(kind: str, value: Any, key: str) -> str:
    if kind == "enum":
        return f"use one of {', '.join(value)}{_close(key, list(value))}"
    if kind == "pattern":
        return _PATTERN_HINTS.get(value, f"names must match {value}")
    if kind == "minLength":
        return "a name must not be empty"
    return "see the schema"


def _type_word(t: str) -> str:
    return {"object": "a mapping", "array": "a list", "string": "a string",
            "number": "a number", "integer": "an integer", "boolean": "true or false",
            "null": "nothing"}.get(t, t)


# Keys of earlier versions of the format: what replaced them and how to rewrite them.
REMOVED_KEYS = {
    ("", "homing"): "`homing` was replaced by named postures; rewrite `homing: {phases: [T1, "
    "T2], joints: {J: {qm: A, qf: B}}}` as `postures: {homing: {waypoints: [{duration: T1, "
    "joints: {J: A}}], duration: T2, joints: {J: B}, lock_wheels: true, profile: quintic}}` "
    "(one phase: no waypoints); `mulinex-gen import-params` converts seed parameter files",
}


def _unknown_key(key: str, allowed: list[str], parent: str) -> str:
    removed = REMOVED_KEYS.get((parent, key))
    if removed:
        return removed
    near = _close(key, allowed)
    where = f"under {parent}" if parent else "at the top level"
    if near:
        return f"unknown key {key!r} {where}{near}"
    return f"unknown key {key!r} {where}; allowed keys: {', '.join(allowed)}"


def _close(word: Any, options: list[str]) -> str:
    if not isinstance(word, str):
        return ""
    lowered = {o.lower(): o for o in options}
    low = word.lower()
    match = difflib.get_close_matches(low, list(lowered), n=1, cutoff=0.6)
    if not match and len(low) >= 3:
        # An abbreviation or its expansion (sim / simulation) is as likely as a typo.
        match = [o for o in lowered if len(o) >= 3 and (low.startswith(o) or o.startswith(low))]
    return f"; did you mean {lowered[match[0]]!r}?" if match else ""


def _prop_description(subschema: dict[str, Any], key: str) -> str:
    text: str = subschema.get("properties", {}).get(key, {}).get("description", "")
    first = text.split(". ")[0].rstrip(".")
    if first[1:2].isupper():  # an acronym: URDF (.urdf) ...
        return first
    return first[:1].lower() + first[1:] if first else "see the schema"


_BOUNDS = {
    "minimum": "is below the minimum",
    "maximum": "is above the maximum",
    "exclusiveMinimum": "must be greater than",
    "exclusiveMaximum": "must be less than",
}


def _entries(n: int) -> str:
    return f"{n} entr{'y' if n == 1 else 'ies'}"


_SIZES: dict[str, Any] = {
    "minItems": lambda inst, v: f"needs at least {_entries(v)}, has {len(inst)}",
    "maxItems": lambda inst, v: f"allows at most {_entries(v)}, has {len(inst)}",
    "minLength": lambda inst, v: "must not be empty" if v == 1 else f"needs {v} characters or more",
    "maxLength": lambda inst, v: f"is {len(inst)} characters long; at most {v} are allowed",
}


def _first_duplicate(items: list[Any]) -> int:
    """Index of the first item that repeats an earlier one, -1 when all are distinct."""
    seen: set[Hashable] = set()
    for i, item in enumerate(items):
        key = _canonical(item)
        if key in seen:
            return i
        seen.add(key)
    return -1


def with_defaults(data: dict[str, Any]) -> dict[str, Any]:
    """A copy of schema-valid `data` with every schema default filled in (recursively)."""
    out: dict[str, Any] = _copied(data)
    _fill(out, schema())
    return out


def _copied(value: Any) -> Any:
    """A deep copy of loaded YAML or JSON (mappings, lists and immutable scalars; load_yaml
    and json build each value anew, so none is shared): copy.deepcopy's result, without its
    memo and dispatch."""
    if isinstance(value, dict):
        return {k: _copied(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_copied(v) for v in value]
    return value


def _fill(node: dict[str, Any], subschema: dict[str, Any]) -> None:
    for key, prop in subschema.get("properties", {}).items():
        if key not in node and "default" in prop:
            node[key] = _copied(prop["default"])
        if isinstance(node.get(key), dict) and prop.get("type") == "object":
            _fill(node[key], prop)
    extra = subschema.get("additionalProperties")
    if isinstance(extra, dict) and extra.get("type") == "object":
        for value in node.values():
            if isinstance(value, dict):
                _fill(value, extra)
