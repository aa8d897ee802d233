# SSPQ: set-up, build, tests and the main job. Every target is idempotent.
PYTHON := /usr/bin/python3
BUILD  := build
OUT    := out/demo

.PHONY: setup build test test-cpp test-python test-venv fuzz asan demo install-freecad clean

setup:
	@bash tools/install_deps.sh

# The developer build: the helper for FreeCAD's interpreter, landing in sspq_workbench/,
# and the C++ tests, in one CMake build folder. pybind11 comes from PyPI (>= 2.12, as
# pyproject.toml requires: Debian 12's 2.10 crashes under NumPy 2), installed into $(BUILD).
# ccache, where present, lets the pip build of another interpreter (make test-venv) reuse
# these objects.
PYBIND11 := $(BUILD)/pybind11
LAUNCHER := $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

build: setup $(BUILD)/build.ninja
	@cmake --build $(BUILD) -j 2

$(PYBIND11)/installed:
	@$(PYTHON) -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
	    --target $(PYBIND11) "pybind11>=2.12" && touch $@

$(BUILD)/build.ninja: $(PYBIND11)/installed
	@cmake -S cpp_helper -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	    -DPython_EXECUTABLE=$(PYTHON) -Dpybind11_DIR=$(CURDIR)/$(PYBIND11)/pybind11/share/cmake/pybind11 \
	    -DSSPQ_BUILD_TESTS=ON $(LAUNCHER) > $(BUILD)/configure.log 2>&1 \
	    || (cat $(BUILD)/configure.log; rm -f $(BUILD)/build.ninja; exit 1)

test-cpp: build
	@cd $(BUILD) && ctest --output-on-failure

test-python: build
	@$(PYTHON) -m pytest -q tests

# The unit suite again under a Python 3.13 (or 3.12) virtual environment with NumPy 2, with
# SSPQ installed by `pip install .` (the helper built for that interpreter); skipped, with a
# message, where no such Python is found. After `build`, whose objects ccache hands on.
test-venv: build
	@bash tools/test_venv.sh

test: test-cpp test-python test-venv

# The whole hostile-input corpus (tests/fuzz; the fast subset is part of `test`); its
# summary table goes to docs/robustness.md.
fuzz: build
	@$(PYTHON) tests/fuzz/run_fuzz.py --write-docs docs/robustness.md

# The helper with AddressSanitizer and UBSan (build-asan/): C++ tests, unit suite, fuzz subset.
asan: setup $(PYBIND11)/installed
	@bash tools/asan.sh

# The main job on a bundled sample shell; results go to $(OUT).
demo: build
	@$(PYTHON) -m sspq_workbench convert -o $(OUT)

# Links this checkout into FreeCAD's user Mod folder as SSPQ (the usual developer install).
install-freecad: build
	@mod=$$(freecadcmd -c "import FreeCAD; print('MODDIR=' + FreeCAD.getUserAppDataDir() + 'Mod')" \
	    | sed -n 's/^MODDIR=//p'); \
	mkdir -p "$$mod" && ln -sfn "$(CURDIR)" "$$mod/SSPQ" && echo "linked $$mod/SSPQ -> $(CURDIR)"

clean:
	rm -rf $(BUILD) build-asan sspq_workbench/_sspq*.so
