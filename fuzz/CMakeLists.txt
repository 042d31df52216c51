# Fuzz targets (docs/hardening.md). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput over one reader and calls the very function the app
# uses (read_scan, parse_poses, parse_meta, parse_groundtruth, EdgeTracker).
#  - always: replay_<name> (the target + replay_main.cpp, any compiler) and the
#    ctest fuzz_replay_<name>, which runs every input kept in corpus/<name>/
#    (the seeds and the crashes found, now fixed): a regression test, also run
#    under ASan/UBSan by scripts/test_sanitize.sh.
#  - EDGETRACK_FUZZ=ON (clang): fuzz_<name>, the libFuzzer executable
#    (scripts/fuzz.sh runs them).
# Hook for a new reader (JSON scans, ROS bags): add fuzz_<name>.cpp, one
# edgetrack_add_fuzz_target(<name> <libraries>) line below and at least one
# seed file in corpus/<name>/.
function(edgetrack_add_fuzz_target name)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  set(exes replay_${name})
  add_executable(replay_${name} ${src} replay_main.cpp)
  if(EDGETRACK_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND exes fuzz_${name})
  endif()
  foreach(exe ${exes})
    target_link_libraries(${exe} PRIVATE ${ARGN})
    # The dataset readers' private headers (parse_* on bytes from memory).
    target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/data/src/dataset
                                              ${CMAKE_CURRENT_SOURCE_DIR})
    edgetrack_set_warnings(${exe})
  endforeach()
  add_test(NAME fuzz_replay_${name}
           COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endfunction()

edgetrack_add_fuzz_target(pcd edgetrack::dataset)
edgetrack_add_fuzz_target(poses edgetrack::dataset)
edgetrack_add_fuzz_target(meta edgetrack::dataset)
edgetrack_add_fuzz_target(groundtruth edgetrack::dataset)
edgetrack_add_fuzz_target(scan2edge edgetrack::perception)

# The importer's readers (issue 6.1), once import/ is part of the build: the
# JSON scans, and ROS bags (importer::read_bag on a temp file: the structural
# check, then rosbag_storage; seeds written by seed_bag.cpp).
if(TARGET edgetrack::import)
  edgetrack_add_fuzz_target(json_scan edgetrack::import)
  edgetrack_add_fuzz_target(bag edgetrack::import)
endif()
