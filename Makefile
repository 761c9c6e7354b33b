# Quick start (README): `make demo` and `make test`. Both set up .venv first.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
APP    := $(VENV)/bin/pyrender-app

.PHONY: setup demo test bench clean

# The scan-line engine is compiled here, once (about a minute per precision; a second when
# numba's cache holds it), so no render waits for it: one stderr line says so while it works.
setup: $(VENV)/.installed
	$(PY) -m pyrender_app.scanline

# PYTHONWARNINGS: setuptools warns on every editable install that the checkout is
# the source, which is what an editable install is for.
$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	PYTHONWARNINGS='ignore:Editable installation' $(PY) -m pip install -q -e '.[test,formats,cluster]'
	touch $@

# The main job: the demo scene rendered with every GL method (named by the registry,
# pyrender_app/shading/methods.py) into out/, the comparison report against float64 Phong
# (out/compare/index.html), and the scan-line engine's comparison of every method it
# runs on this scene, its own methods included (out/compare-scanline/).
# DEMO_SIZE: the size the README's method table is measured at (benchmarks/method_pictures.py),
# so the compare page `make demo` writes shows the README's numbers.
DEMO_SIZE := --width 320 --height 240

demo: setup
	mkdir -p out
	for m in $$($(PY) -c 'from pyrender_app.shading.methods import NAMES; print(*NAMES)'); do \
		$(APP) render assets/demo.toml $(DEMO_SIZE) --method $$m --output out/demo-$$m.png || exit 1; done
	$(APP) compare assets/demo.toml $(DEMO_SIZE) --out out/compare
	$(APP) compare assets/demo.toml $(DEMO_SIZE) --engine scanline --out out/compare-scanline
	@echo "wrote out/demo-*.png, out/compare/index.html and out/compare-scanline/index.html"

test: setup
	$(PY) -m pytest -q

bench: setup
	$(APP) bench assets/demo.toml --out out/bench

clean:
	rm -rf out .pytest_cache
