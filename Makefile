# Two commands on a fresh machine:  `make generate`  and  `make test`.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-$(shell cat pyproject.toml | cksum | cut -d' ' -f1)

.PHONY: generate check validate test lint bench bench-urdf clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -e '.[dev]'
	rm -f $(VENV)/.installed-* && touch $(STAMP)

generate: $(STAMP)  ## validate and generate every example robot into generated/
	$(VENV)/bin/mulinex-gen generate

check: $(STAMP)  ## exit 1 with a diff when generated/ is out of date
	$(VENV)/bin/mulinex-gen check

validate: $(STAMP)
	$(VENV)/bin/mulinex-gen validate

test: $(STAMP)  ## the whole test suite (lint and types included)
	$(VENV)/bin/ruff check generator tests
	$(VENV)/bin/mypy
	$(PY) -m pytest

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache

bench: $(STAMP)  ## control-loop + generation benchmarks -> benchmarks/results.json (~15 min)
	$(PY) benchmarks/run.py
	$(PY) benchmarks/large_urdf.py  # validate vs xacro time of a 1 MB and a 20 MB URDF

bench-urdf: $(STAMP)  ## only the large-URDF benchmark
	$(PY) benchmarks/large_urdf.py
