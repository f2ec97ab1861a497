# The two commands a newcomer needs: `make demo` and `make test`. Both set everything up.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT_PACKAGES := freecad xvfb xauth chromium openscad zsh
NPM_STAMP := web/node_modules/.installed

.PHONY: setup apt npm demo test bench web clean

setup: $(STAMP) apt npm

$(STAMP): requirements.lock pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -r requirements.lock
	$(BIN)/pip install -q --no-deps -e .
	@touch $(STAMP)

# Debian's FreeCAD 0.20.2 and Xvfb for the workbench and GUI tests, Chromium for the configurator's
# browser test, OpenSCAD 2021.01 for the parameter-file tests and its resize() comparison, zsh
# for the shell-completion test, installed only when missing
apt:
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q $$missing; \
	fi

# three.js for the configurator page, playwright-core and the glTF validator for its tests
npm: $(NPM_STAMP)

$(NPM_STAMP): web/package.json web/package-lock.json
	@command -v npm >/dev/null || { $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q nodejs npm; }
	cd web && npm ci --no-audit --no-fund --loglevel=error
	@touch $(NPM_STAMP)

demo: setup
	$(BIN)/python -m scripts.demo

test: setup
	$(BIN)/ruff check --quiet .
	$(BIN)/python -m pytest -n 2 -q

bench: setup
	$(BIN)/python -m scripts.evaluation

# the configurator page on http://127.0.0.1:8000/ (PORT=... to change)
web: setup
	$(BIN)/python -m scripts.web --port $(or $(PORT),8000)

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis
