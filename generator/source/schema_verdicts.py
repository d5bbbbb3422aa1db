"""Schema verdicts kept across descriptions: a value found valid against a subschema of the
robot schema is valid against it again, so the descriptions of a fleet, which share most of
their sections, are validated only where they differ.

The verdict is a function of the subschema and the value alone when the schema is one
resource (a single `$id`) without dynamic references: then no subschema means something else
where it is reached from. `applies` checks that of the schema. Only verdicts without errors are
kept (an error carries its path, and is reported anyway); a value is keyed with its exact
types (1, 1.0 and true are three keys, a mapping's key order counts), least recently used
first, at most _KEPT.limit.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterator
from typing import Any

import jsonschema

from generator.base.recent import Recent

# -> the subschema (so its id stays its own)
_KEPT: Recent[tuple[int, Hashable], object] = Recent(1024)
_DYNAMIC = frozenset({"$dynamicRef", "$dynamicAnchor", "$recursiveRef", "$recursiveAnchor"})


def applies(schema: Any) -> bool:
    """Whether every subschema of `schema` gives one verdict per value wherever it is used."""
    ids = 0
    stack = [schema]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            if _DYNAMIC.intersection(node):
                return False
            ids += "$id" in node
            stack.extend(node.values())
        elif isinstance(node, list):
            stack.extend(node)
    return ids <= 1


def exact(value: Any) -> Hashable:
    """A key equal only for values of the same types, in the same order."""
    kind = type(value)
    if kind is dict:
        return (dict, tuple((k, exact(v)) for k, v in value.items()))
    if kind is list:
        return (list, tuple(exact(v) for v in value))
    return (kind, value)


def properties(validator: Any, properties: dict[str, Any], instance: Any, _schema: Any) \
        -> Iterator[jsonschema.ValidationError]:
    """The `properties` keyword as jsonschema checks it, skipping a property whose value was
    found valid against its subschema before."""
    if not validator.is_type(instance, "object"):
        return
    for name, subschema in properties.items():
        if name not in instance:
            continue
        key = (id(subschema), exact(instance[name]))
        if _KEPT.get(key) is not None:
            continue
        errors = list(validator.descend(instance[name], subschema, path=name,
                                        schema_path=name))
        if errors:
            yield from errors
            continue
        _KEPT.put(key, subschema)
