# One command to set up and run the main job (`make demo`), one to set up and run the tests (`make test`).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q -e '.[test,bench]'
	touch $(STAMP)

.PHONY: demo test bench
demo: $(STAMP)
	$(BIN)/softridge theta --stretch 1:1.5:11

test: $(STAMP)
	$(BIN)/python -m pytest -q
