#!/usr/bin/env bash
# `make asan`: the helper built with -fsanitize=address,undefined in build-asan/, then the C++
# tests, the fast fuzz subset and the Python unit suite run against it. Any sanitizer report
# fails the run (UBSan does not recover; ASan aborts on the first error).
#
# The sanitized module goes to build-asan/package/sspq_workbench/, next to links to the
# package's Python files, so the normal build in sspq_workbench/ is left alone. Python itself
# is not instrumented, so libasan (and libstdc++) are preloaded; leak detection is off for Python (the
# interpreter keeps its objects at exit), on for the C++ tests.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build-asan
PACKAGE=$BUILD/package
PYTHON=/usr/bin/python3
start=$(date +%s)

if [ ! -f $BUILD/build.ninja ]; then
  mkdir -p $BUILD
  cmake -S cpp_helper -B $BUILD -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DPython_EXECUTABLE=$PYTHON -DSSPQ_SANITIZE=ON \
    -DSSPQ_BUILD_TESTS=ON -Dpybind11_DIR="$PWD/build/pybind11/pybind11/share/cmake/pybind11" \
    -DSSPQ_MODULE_DIR="$PWD/$PACKAGE/sspq_workbench" > $BUILD/configure.log 2>&1 \
    || { cat $BUILD/configure.log; rm -f $BUILD/build.ninja; exit 1; }
fi
cmake --build $BUILD -j 2
built=$(date +%s)

# The package: every entry of sspq_workbench/ but the normal module, linked; resources/ too
# (the package finds its samples at ../resources).
mkdir -p $PACKAGE/sspq_workbench
for entry in sspq_workbench/*; do
  case "$entry" in *_sspq*.so|*__pycache__) continue ;; esac
  ln -sfn "$PWD/$entry" "$PACKAGE/sspq_workbench/$(basename "$entry")"
done
ln -sfn "$PWD/resources" "$PACKAGE/resources"

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd $BUILD && ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
  LSAN_OPTIONS=suppressions="$PWD/../tools/lsan.supp" ctest --output-on-failure)
tested_cpp=$(date +%s)

# libstdc++ preloaded too: Python does not link it, and without it ASan's __cxa_throw
# interceptor finds no real __cxa_throw and aborts at the helper's first C++ exception.
LIBASAN="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libstdc++.so)"
export ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1:hard_rss_limit_mb=8000
export PYTHONPATH="$PWD/$PACKAGE"
# From inside build-asan/, so that the checkout's own sspq_workbench/ is not on sys.path.
(cd $BUILD && LD_PRELOAD="$LIBASAN" $PYTHON -c "import sspq_workbench._sspq as m; print('sanitized helper:', m.__file__)")
LD_PRELOAD="$LIBASAN" $PYTHON tests/fuzz/run_fuzz.py --subset --timeout 240
fuzzed=$(date +%s)
(cd $BUILD && LD_PRELOAD="$LIBASAN" $PYTHON -m pytest -q -p no:cacheprovider ../tests/unit)
echo "make asan: build $((built - start)) s, C++ tests $((tested_cpp - built)) s, fuzz subset" \
     "$((fuzzed - tested_cpp)) s, unit suite $(($(date +%s) - fuzzed)) s"
