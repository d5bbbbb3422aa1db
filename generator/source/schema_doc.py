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


def _resolve(node: dict[str, Any], root: dict[str, Any]) -> dict[str, Any]:
    """`node` with a local `$ref` (#/a/b) replaced by its target, its own keys kept."""
    ref = node.get("$ref")
    if not isinstance(ref, str) or not ref.startswith("#/"):
        return node
    target: dict[str, Any] = root
    for part in ref[2:].split("/"):
        target = target[part]
    return {**target, **{k: v for k, v in node.items() if k != "$ref"}}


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
        extra = node["additionalProperties"]
        return "map of mapping" if "$ref" in extra else f"map of {_type(extra)}"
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


def _rows(node: dict[str, Any], prefix: str, required: set[str],
          root: dict[str, Any]) -> Iterator[str]:
    for key, raw in node.get("properties", {}).items():
        prop = _resolve(raw, root)
        path = f"{prefix}{key}"
        default = f"`{json.dumps(prop['default'])}`" if "default" in prop else (
            "**required**" if key in required else "")
        kind = _type(prop)
        bounds = _bounds(prop)
        text = prop.get("description", "").replace("|", "\\|")
        yield f"| `{path}` | {kind}{' (' + bounds + ')' if bounds else ''} | {default} | {text} |"
        if prop.get("type") == "object" and "properties" in prop and "$ref" not in raw:
            yield from _rows(prop, f"{path}.", set(prop.get("required", [])), root)
        extra = prop.get("additionalProperties")
        if isinstance(extra, dict):
            extra = _resolve(extra, root)
        if isinstance(extra, dict) and "properties" in extra:
            yield from _rows(extra, f"{path}.<name>.", set(extra.get("required", [])), root)


def markdown(schema: dict[str, Any]) -> str:
    lines = [
        f"Schema: `schemas/robot.schema.json` (JSON Schema draft 2020-12). {schema['description']}",
        "",
        "| key | type | default | meaning |",
        "|---|---|---|---|",
        *_rows(schema, "", set(schema.get("required", [])), schema),
    ]
    return "\n".join(lines) + "\n"
