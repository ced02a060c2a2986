# The two commands a new user needs: `make book` and `make test`.
# Both create .venv from python3, install the pinned requirements and the
# package, then do their job.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
MATHJAX_VERSION := 3.2.2
MATHJAX := $(VENV)/mathjax/node_modules/mathjax/es5/tex-mml-chtml.js

.PHONY: venv test book browser chromium lab bench nbref clean

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --disable-pip-version-check -q -r requirements.txt
	$(BIN)/python -m pip install --disable-pip-version-check -q --no-deps --no-build-isolation -e .
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest --nbval-lax --nbval-sanitize-with tests/nbval_sanitize.cfg

# MathJax comes from the npm registry, so the report needs no network to view.
$(MATHJAX):
	npm install --no-save --no-audit --no-fund --prefix $(VENV)/mathjax mathjax@$(MATHJAX_VERSION)

# `make book SET="n_contact=2 m2=0.18"` rebuilds the whole report with those
# parameters (SI units, names as LRAParameters) into _build/set-<values>/.
SET ?=
SETDIR := _build/set-$(shell printf '%s' '$(SET)' | tr -c 'A-Za-z0-9.=_-' '_')

book: $(STAMP) $(MATHJAX)
ifeq ($(strip $(SET)),)
	$(BIN)/jupyter-book build . -W -n --keep-going
else
	$(BIN)/python -c "from lra_lib.study import study_parameters; study_parameters('$(SET)')"
	LRA_SET='$(SET)' $(BIN)/jupyter-book build . --path-output $(SETDIR) -W -n --keep-going
	@echo "report with SET=$(SET): $(SETDIR)/_build/html/index.html"
endif

# Debian's Chromium and its driver, for the browser test of the built report.
chromium:
	@command -v chromium >/dev/null && command -v chromedriver >/dev/null || \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver)

# Every page of the built report in headless Chromium (after `make book`).
browser: $(STAMP) chromium
	LRA_REQUIRE_BROWSER=1 $(BIN)/python -m pytest tests/test_report_browser.py

# The live explorer in JupyterLab, bound to localhost.
lab: $(STAMP)
	$(BIN)/jupytext --to ipynb --update explorer/lra_explorer.md -o explorer/lra_explorer.ipynb 2>/dev/null || \
	  $(BIN)/jupytext --to ipynb explorer/lra_explorer.md -o explorer/lra_explorer.ipynb
	$(BIN)/jupyter lab --ip=127.0.0.1 --no-browser $(if $(filter 0,$(shell id -u)),--allow-root) explorer/lra_explorer.ipynb

bench: $(STAMP)
	$(BIN)/lra bench

clean:
	rm -rf _build .pytest_cache

nbref: $(STAMP)
	$(BIN)/python -m tests.nbref
