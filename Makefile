# Quick start (README): `make demo` and `make test`. Both set up .venv first.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
APP    := $(VENV)/bin/pyrender-app
METHODS := phong gouraud duff hybrid reflection newton unnormalized

.PHONY: setup demo test bench clean

setup: $(VENV)/.installed

# PYTHONWARNINGS: setuptools warns on every editable install that the checkout is
# the source, which is what an editable install is for.
$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	PYTHONWARNINGS='ignore:Editable installation' $(PY) -m pip install -q -e '.[test]'
	touch $@

# The main job: the demo scene rendered with every method into out/,
# plus the comparison report against float64 Phong (out/compare/index.html).
demo: setup
	mkdir -p out
	for m in $(METHODS); do $(APP) render assets/demo.toml --method $$m --output out/demo-$$m.png || exit 1; done
	$(APP) compare assets/demo.toml --out out/compare
	@echo "wrote out/demo-*.png and out/compare/index.html"

test: setup
	$(PY) -m pytest -q

bench: setup
	$(APP) bench assets/demo.toml --out out/bench

clean:
	rm -rf out .pytest_cache
