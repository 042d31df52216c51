# Sourced by test_sanitize.sh and fuzz.sh: sanitizer run-time options.
# A UBSan report aborts (the code is also built with -fno-sanitize-recover=all),
# so does an ASan one; leaks are reported (LeakSanitizer) and fail the run.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
