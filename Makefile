# Two commands do everything on a fresh machine (README):
#   make demo   set up (venv, pinned packages, plugin build), then run the demo
#   make test   set up, then run the test suite
# Set-up steps are stamped in the venv: a rerun with nothing changed redoes nothing.

PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip --disable-pip-version-check --quiet

BUILD_DEPS := $(VENV)/.build-deps
INSTALLED := $(VENV)/.installed
PLUGIN_SOURCES := $(wildcard pair_style/*.cpp pair_style/*.h lammps_inputs/*) pair_style/CMakeLists.txt

.PHONY: demo test test-slow lint setup clean

DEMO ?= demo

# a 24 x 24 packing compressed to 0.2 % (scenes/demo.toml); its last checkpoint replayed
# with a delta pulse on the right wall and without (the reference); the pulse's arrival
# map and speed, the stress-strain curve and the sliding contacts, and the pulse's movie
DEMO_RUN = $(DEMO)/biaxial_compression
DEMO_REPLAY = --run $(DEMO_RUN) --strain 0.002 --duration 4
demo: $(INSTALLED)
	$(VENV)/bin/granacoustics info
	rm -rf $(DEMO)
	$(VENV)/bin/granacoustics prepare --scene scenes/demo.toml --out $(DEMO)
	$(VENV)/bin/granacoustics biaxial --scene scenes/demo.toml --packing $(DEMO) --mode compression
	$(VENV)/bin/granacoustics replay $(DEMO_REPLAY) --signal delta --amplitude 1e-4 --out $(DEMO)/pulse.h5
	$(VENV)/bin/granacoustics replay $(DEMO_REPLAY) --signal none --out $(DEMO)/reference.h5
	$(PY) analysis/pulse.py --replay $(DEMO)/pulse.h5 --reference $(DEMO)/reference.h5 --out $(DEMO)
	$(PY) analysis/fig01_stress_strain.py --run compression=$(DEMO_RUN) --out $(DEMO)/fig1_stress_strain.png
	$(PY) analysis/fig03_sliding_contacts.py --run compression=$(DEMO_RUN) --out $(DEMO)/fig3_sliding_contacts.png
	$(VENV)/bin/granacoustics movie $(DEMO)/pulse.h5 --reference $(DEMO)/reference.h5 --every 8 --out $(DEMO)/pulse.gif --quiet
	@echo "demo: packing, run, replays and figures in $(DEMO)/"

test: $(INSTALLED) lint
	$(PY) -m pytest

# the Python and C++ layouts (pyproject.toml [tool.ruff], pair_style/.clang-format)
lint: $(INSTALLED)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/clang-format --dry-run --Werror pair_style/*.cpp pair_style/*.h

# pytest exits 5 when no test is marked slow
test-slow: $(INSTALLED)
	$(PY) -m pytest -m slow || test $$? -eq 5

setup: $(INSTALLED)

$(PY):
	$(PYTHON) -m venv $(VENV)

# the plugin is compiled against the lammps wheel, so the build runs in the venv
# (no build isolation) with the build requirements that pyproject.toml names
$(BUILD_DEPS): pyproject.toml | $(PY)
	$(PY) -c "import subprocess, sys, tomllib; \
	requires = tomllib.load(open('pyproject.toml', 'rb'))['build-system']['requires']; \
	subprocess.check_call([sys.executable, '-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', 'cmake', 'ninja', *requires])"
	touch $@

$(INSTALLED): $(BUILD_DEPS) $(PLUGIN_SOURCES) pyproject.toml
	$(PIP) install --no-build-isolation -e ".[test]"
	touch $@

clean:
	rm -rf build $(VENV)
