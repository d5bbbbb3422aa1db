"""The description format reference, as Markdown, generated from the JSON Schema.

README.md embeds this text between markers; a test keeps the two identical, so the docs
cannot drift from the schema (`mulinex-gen schema --markdown`).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

BEGIN = "<!-- BEGIN format reference (mulinex-gen schema --markdown) -->"
END = "<!-- END format reference -->"


def _type(node: dict[str, Any]) -> str:
    if "const" in node:
        return f"`{json.dumps(node['const'])}`"
    if "enum" in node:
        return " \\| ".join(f"`{e}`" for e in node["enum"])
    if "anyOf" in node:
        return " or ".join(_type(n) for n in node["anyOf"])
    kind = node.get("type", "")
    if isinstance(kind, list):
        return " or ".join(str(k) for k in kind)
    if kind == "array":
        return f"list of {_type(node.get('items', {})) or 'values'}"
    if kind == "object" and isinstance(node.get("additionalProperties"), dict):
        return f"map of {_type(node['additionalProperties'])}"
    return {"object": "mapping"}.get(str(kind), str(kind))


def _bounds(node: dict[str, Any]) -> str:
    parts = []
    for key, sign in (("exclusiveMinimum", ">"), ("minimum", "≥"), ("exclusiveMaximum", "<"),
                      ("maximum", "≤")):
        if key in node:
            parts.append(f"{sign} {node[key]:g}")
    if "pattern" in node:
        parts.append(f"matches `{node['pattern']}`")
    return ", ".join(parts)


def _rows(node: dict[str, Any], prefix: str, required: set[str]) -> Iterator[str]:
    for key, prop in node.get("properties", {}).items():
        path = f"{prefix}{key}"
        default = f"`{json.dumps(prop['default'])}`" if "default" in prop else (
            "**required**" if key in required else "")
        kind = _type(prop)
        bounds = _bounds(prop)
        text = prop.get("description", "").replace("|", "\\|")
        yield f"| `{path}` | {kind}{' (' + bounds + ')' if bounds else ''} | {default} | {text} |"
        if prop.get("type") == "object" and "properties" in prop:
            yield from _rows(prop, f"{path}.", set(prop.get("required", [])))
        extra = prop.get("additionalProperties")
        if isinstance(extra, dict) and "properties" in extra:
            yield from _rows(extra, f"{path}.<name>.", set(extra.get("required", [])))


def markdown(schema: dict[str, Any]) -> str:
    lines = [
        f"Schema: `schemas/robot.schema.json` (JSON Schema draft 2020-12). {schema['description']}",
        "",
        "| key | type | default | meaning |",
        "|---|---|---|---|",
        *_rows(schema, "", set(schema.get("required", []))),
    ]
    return "\n".join(lines) + "\n"
