"""The single Jinja environment of render/environment.py: a template's globals are one dict
holding the environment's (Jinja's ChainMap is walked in Python at every render), and what a
template reads of them is what Jinja's own environment gives."""

from __future__ import annotations

import jinja2

from generator.render import environment as env


def test_a_template_sees_the_environment_globals_as_one_dict() -> None:
    e = env.environment()
    source = "{% set ns = namespace(n=0) %}{% for i in range(3) %}{% set ns.n = ns.n + i %}" \
        "{% endfor %}{{ ns.n }} {{ dict(a=1).a }} {{ x }}"
    template = e.from_string(source)
    assert type(template.globals) is dict and template.globals.keys() >= e.globals.keys()
    assert template.render(x="y") == jinja2.Environment().from_string(source).render(x="y") \
        == "3 1 y"
    own = e.from_string("{{ g }} {{ range(2) | list }}", globals={"g": "mine"})
    assert own.render() == "mine [0, 1]" and "g" not in e.globals
