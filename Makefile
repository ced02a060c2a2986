# The two commands a new user needs: `make book` and `make test`.
# Both create .venv from python3, install the pinned requirements and the
# package, then do their job.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: venv test book bench nbref clean

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --disable-pip-version-check -q -r requirements.txt
	$(BIN)/python -m pip install --disable-pip-version-check -q --no-deps --no-build-isolation -e .
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest --nbval-lax --nbval-sanitize-with tests/nbval_sanitize.cfg

book: $(STAMP)
	$(BIN)/jupyter-book build . -W -n --keep-going

bench: $(STAMP)
	$(BIN)/lra bench

clean:
	rm -rf _build .pytest_cache

nbref: $(STAMP)
	$(BIN)/python -m tests.nbref
