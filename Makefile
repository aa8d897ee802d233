# SSPQ: set-up, build, tests and the main job. Every target is idempotent.
PYTHON := /usr/bin/python3
BUILD  := build
OUT    := out/demo

.PHONY: setup build test test-cpp test-python fuzz asan demo install-freecad clean

setup:
	@bash tools/install_deps.sh

# The helper is built against FreeCAD's interpreter and lands in sspq_workbench/.
build: setup
	@test -f $(BUILD)/build.ninja || (mkdir -p $(BUILD) && cmake -S cpp_helper -B $(BUILD) -G Ninja \
	    -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=$(PYTHON) > $(BUILD)/configure.log 2>&1 \
	    || (cat $(BUILD)/configure.log; rm -f $(BUILD)/build.ninja; exit 1))
	@cmake --build $(BUILD) -j 2

test-cpp: build
	@cd $(BUILD) && ctest --output-on-failure

test-python: build
	@$(PYTHON) -m pytest -q tests

test: test-cpp test-python

# The whole hostile-input corpus (tests/fuzz; the fast subset is part of `test`); its
# summary table goes to docs/robustness.md.
fuzz: build
	@$(PYTHON) tests/fuzz/run_fuzz.py --write-docs docs/robustness.md

# The helper with AddressSanitizer and UBSan (build-asan/): C++ tests, unit suite, fuzz subset.
asan: setup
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
