#!/usr/bin/env bash
# Installs what is missing, builds, and runs the test suite with CTest. This is what CI runs
# (.ci/run).
#
#   scripts/test.sh [--normal | --sanitize] [--quiet] [-- CTEST_ARGS...]
#     (default)   the normal suite in build/, then the sanitizer suite in build-asan/
#     --normal    only the normal suite (build/)
#     --sanitize  only the sanitizer suite (build-asan/, AddressSanitizer + UBSan)
#     --quiet     less output (failing tests still show theirs)
#     -- ARGS     passed to ctest, e.g. `scripts/test.sh --normal -- -L core`
# Environment: JOBS (parallel tests and compile jobs; default: all cores),
# MESHCOLORS_ASAN_LABELS (ctest -L regex limiting the sanitizer suite; default: the
# library layers' own tests and the examples, leaving out cli, docs and gl, whose time goes
# into process start-up and llvmpipe, which the sanitizers slow down several times, python
# (an uninstrumented interpreter), cad (OpenCASCADE's own allocations) and package (CMake
# consumers, the same in both builds); "." runs them all). With the default labels the
# sanitizer build makes only what they run: those test binaries and the examples.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

normal=1
sanitize=1
quiet=0
ctest_extra=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --normal) normal=1; sanitize=0 ;;
        --sanitize) normal=0; sanitize=1 ;;
        --quiet) quiet=1 ;;
        --) shift; ctest_extra=("$@"); break ;;
        -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "scripts/${0##*/}"; exit 0 ;;
        *) echo "test.sh: unknown option '$1'" >&2; exit 2 ;;
    esac
    shift
done
say() { if [[ $quiet == 0 ]]; then echo "test: $*"; fi; }

jobs="${JOBS:-$(nproc)}"
# The sanitizer suite's labels (see above).
asan_labels="${MESHCOLORS_ASAN_LABELS-^(core|nurbs|io|subdiv|bake|atlas|rt|examples)\$}"
asan_targets=""
if [[ -z ${MESHCOLORS_ASAN_LABELS+x} ]]; then
    asan_targets="core_tests nurbs_tests io_tests subdiv_tests bake_tests atlas_tests rt_tests"
    for example in examples/[0-9]*.cpp examples/make_*.cpp; do
        example=${example##*/}
        asan_targets+=" ${example%.cpp}"
    done
fi
build_args=()
ctest_args=(--output-on-failure -j "$jobs")
if [[ $quiet == 1 ]]; then
    build_args=(--quiet)
fi
# ctest, with the lines of passing tests left out in --quiet mode (failures keep their
# output: --output-on-failure).
run_ctest() {
    if [[ $quiet == 1 ]]; then
        ctest "$@" | { grep -v -E '^ *(Start +[0-9]+:|[0-9]+/[0-9]+ Test +#[0-9]+: .* Passed)' || true; }
    else
        ctest "$@"
    fi
}

failed=()
summary=()
suite() {  # suite NAME BUILD_DIR BUILD_FLAGS... -- CTEST_FLAGS...
    local name=$1 dir=$2
    shift 2
    local flags=()
    while [[ $1 != -- ]]; do flags+=("$1"); shift; done
    shift
    local start=$SECONDS
    scripts/build.sh "${flags[@]}" "${build_args[@]}"
    local built=$((SECONDS - start))
    say "ctest --test-dir $dir ${ctest_args[*]} $* ${ctest_extra[*]}"
    local rc=0
    run_ctest --test-dir "$dir" "${ctest_args[@]}" "$@" "${ctest_extra[@]}" || rc=$?
    # LeakSanitizer's own tracer now and then crashes while it stops a process's threads at
    # exit ("Tracer caught signal 11 ... LeakSanitizer has encountered a fatal error": seen
    # once in examples.09_anisotropic, not reproduced in 54 runs): no leak check happened,
    # which is not a leak report. Then the failed tests run once more, and their second run
    # decides; any other failure fails again.
    local log="$dir/Testing/Temporary/LastTest.log"
    if [[ $rc != 0 && $name == sanitize ]] &&
        grep -q 'LeakSanitizer has encountered a fatal error' "$log" 2>/dev/null; then
        say "LeakSanitizer's tracer crashed in a test (no leak check ran): the failed tests once more"
        rc=0
        run_ctest --test-dir "$dir" "${ctest_args[@]}" --rerun-failed || rc=$?
    fi
    summary+=("$name: build ${built} s, tests $((SECONDS - start - built)) s, $([[ $rc == 0 ]] && echo passed || echo FAILED)")
    if [[ $rc != 0 ]]; then failed+=("$name"); fi
}

if [[ $normal == 1 ]]; then
    suite normal build --
fi
if [[ $sanitize == 1 ]]; then
    label_args=()
    if [[ -n $asan_labels ]]; then label_args=(-L "$asan_labels"); fi
    # Leaks are errors; UBSan stops at the first report and prints a stack.
    # new_delete_type_mismatch=0: OpenImageIO 2.4's TextureSystem::destroy deletes its
    # implementation object through the base class, which ASan reports inside the library
    # (seen in every bake test; not meshcolors code).
    export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:new_delete_type_mismatch=0}"
    export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
    # OpenCASCADE's own never-freed allocations (scripts/lsan.supp says which and why).
    export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
    MESHCOLORS_BUILD_TARGETS="$asan_targets" suite sanitize build-asan --sanitize -- "${label_args[@]}"
fi

for line in "${summary[@]}"; do echo "test: $line"; done
if [[ ${#failed[@]} -gt 0 ]]; then
    echo "test: FAILED: ${failed[*]}" >&2
    exit 1
fi
echo "test: all suites passed"
