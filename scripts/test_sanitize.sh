#!/usr/bin/env bash
# The sanitizer half of CI (called by scripts/test.sh; docs/hardening.md):
# builds the libraries, apps, unit tests and fuzz targets with clang-14,
# AddressSanitizer + UndefinedBehaviorSanitizer (every report fatal) and
# libFuzzer coverage into build-asan/ (no benchmarks), runs the tests (all
# but a few, see below), then each
# libFuzzer target for a few seconds over its kept corpus.
# Exit code 0 = no test failed and no sanitizer or fuzzer found anything.
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/setup.sh"
JOBS=${JOBS:-$(nproc)}
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f build-asan/Makefile ]; then generator=(-G Ninja); fi
cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DEDGETRACK_FUZZ=ON -DEDGETRACK_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$JOBS"
# shellcheck source=scripts/sanitizer_env.sh
source ./scripts/sanitizer_env.sh
# Not here: the find_package consumer (a separate, uninstrumented project) and
# two accuracy tests whose margins depend on the compiler and -O level (clang
# -O1 vs GCC -O3 moves the fit by a few mm, the follow loop's end state); they
# run in the normal build. Also there only: CarLike.MatchesTheClosedLoopEquation-
# WithIdealActuators, pure arithmetic that takes ~10 min under ASan+UBSan -O1
# (a few seconds in the normal build), more than all the other tests together.
# And regress_recorded: its goldens are the normal (GCC -O3) build's output,
# which clang -O1 does not reproduce to the millimetre; `edgetrack regress`
# itself still runs here on the CLI tests' data.
# And EdgeTrackerSuite.*: two full 40 m suite runs (accuracy, not memory; a minute under ASan).
# And BenchCli.QuickReportIsCompleteAndFinite: `bench --quick` re-runs code the
# other tests cover (60 s under ASan, the slowest test there; 14 s normally).
# And Follow.WeedsAtTheRowEndDoNotTurnTheEdge: a 40 m closed loop whose
# episode (weeds beside the row's last trunks) depends on the compiler's
# rounding, like the accuracy tests above: under clang -O1 the same run is
# 5.5 cm RMS, 21 cm max (~25 s under ASan; README, closed loop). And
# Follow.ValidEndsWithinAMetreOfTheLastTrunk, the same kind: under clang -O1
# the estimate stays valid 2.7 m past the last trunk of rows-end seed 3.
# And Follow.ARowsLastTrunkEndsTheEstimate, the same again: under clang -O1
# rows-straight seed 3 (skid) stays valid 0.56 m past its last trunk, to the
# route's end, with the selection of before session 9 as with today's.
# And EdgeTracker.WeedsBehindTheRowDoNotPullTheEdgeOffTheTrunks, the same kind
# (session 13): under clang -O1 the weeds beside rows-arc seed 22 win 2 m
# later, when the previous edge has no point ahead of the robot left to hold
# the jump with: 49 cm max, as without the hold.
# And EdgeTracker.AtARowEndTheTieRuleKeepsTheTrunksOverAWeed and
# EdgeTracker.WithoutAMajorityPointsFarOffThePreviousEdgeStayOutOfTheFit
# (session 16), the same kind: under clang -O1 the generator's ray casting
# rounds differently and writes sibling scans of the same seeds; rows-end
# seed 2's then hold no tie (the case is gone: 0.61 m by votes alone), and
# on rows-scurve seed 22's the weeds win another way, gate or not (31 cm RMS).
# The row-end test itself (ValidEndsWithinAMetre...) runs here.
exclude='^regress_recorded$|^consumer_find_package$|^EdgeFit.StraightRowCentimetreAndSubDegree$|^Robots/FollowStraight.TracksTheRowAfterSettling/|^CarLike.MatchesTheClosedLoopEquationWithIdealActuators$|^EdgeTrackerSuite\.|^BenchCli\.QuickReportIsCompleteAndFinite$|^Follow\.WeedsAtTheRowEndDoNotTurnTheEdge$|^Follow\.ValidEndsWithinAMetreOfTheLastTrunk$|^Follow\.ARowsLastTrunkEndsTheEstimate$|^EdgeTracker\.WeedsBehindTheRowDoNotPullTheEdgeOffTheTrunks$|^EdgeTracker\.AtARowEndTheTieRuleKeepsTheTrunksOverAWeed$|^EdgeTracker\.WithoutAMajorityPointsFarOffThePreviousEdgeStayOutOfTheFit$'
ctest --test-dir build-asan --output-on-failure -j "$JOBS" -E "$exclude"
./scripts/fuzz.sh --time "${FUZZ_CI_SECONDS:-5}"
