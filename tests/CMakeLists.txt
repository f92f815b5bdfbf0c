# Cross-layer tests and the fixtures they share. Unit tests live beside their code.
# The three executables whose tests are all labelled no_sanitizer (cli_experiment_test,
# mavlink_e2e_test, cli_shard_test) are not built in the sanitizer build (VDOCK_SANITIZE):
# scripts/test.sh runs them in the Release stage only.
add_library(vdock_test_support STATIC support/synthetic_stereo.cc)
target_include_directories(vdock_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vdock_test_support PUBLIC vdock_camera vdock_target opencv_imgproc)

vdock_add_test(marker_estimation_test SOURCES marker_estimation_test.cc
  DEPS vdock_estimate vdock_test_support)
# The RM-GA's stages in isolation and its options' validation.
vdock_add_test(rmga_stages_test SOURCES rmga_stages_test.cc DEPS vdock_estimate vdock_test_support)
vdock_add_test(pose_verification_test SOURCES pose_verification_test.cc pose_hypotheses_test.cc
  DEPS vdock_estimate vdock_test_support)
# The RM-GA's refinement on rendered turbid frames (simulator + estimator).
vdock_add_test(rim_refinement_test SOURCES rim_refinement_test.cc DEPS vdock_estimate vdock_sim)
vdock_add_test(sphere_rim_test SOURCES sphere_rim_test.cc DEPS vdock_estimate opencv_imgproc)
# The fitness map's axes, and its peak at the true pose on a rendered pair.
vdock_add_test(fitness_map_test SOURCES fitness_map_test.cc DEPS vdock_estimate vdock_sim)

add_executable(make_example_pair support/make_example_pair.cc)
target_link_libraries(make_example_pair PRIVATE vdock_test_support vdock_core opencv_imgcodecs)

vdock_add_test(cli_test SOURCES cli_test.cc DEPS vdock_core)
target_compile_definitions(cli_test PRIVATE VDOCK_BINARY="$<TARGET_FILE:vdock>"
  VDOCK_MAKE_EXAMPLE="$<TARGET_FILE:make_example_pair>" VDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test vdock make_example_pair)
target_include_directories(cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The experiment and learned-detector commands in their quick forms (cli_experiment_test.cc).
# Labelled no_sanitizer (and cost): whole quick sweeps through the CLI, 10-60 s each under
# the sanitizers (200 s of the stage's CPU), so test.sh runs them in the Release stage only.
# The code they drive runs under ASan + UBSan through other tests: runDockingTrial and the
# docking-lighting/-sweep writers (experiment_test RunDockingTrial.*, DockingTrials.*,
# Cli.DockWritesLogSummaryAndPlotsAndEndsAtItsTimeout), runLedCurrent (RunLedCurrent.*),
# the arm-range trials (experiment_arm_test ArmRangeTrials.*), train-detector through the
# CLI (CliArm.TrainDetectorPacksACyclesSetAndTrainsOnItAndRefusesAForeignConnector, learn_test
# ConnectorDetectorTraining.*), evaluate-connector through the CLI (CliArm.EvaluateConnector*).
if(VDOCK_BUILD_TESTS AND NOT VDOCK_SANITIZE)
  include(GoogleTest)
  add_executable(cli_experiment_test cli_experiment_test.cc)
  target_link_libraries(cli_experiment_test PRIVATE vdock_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(cli_experiment_test PRIVATE VDOCK_BINARY="$<TARGET_FILE:vdock>"
    VDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cli_experiment_test vdock)
  target_include_directories(cli_experiment_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(cli_experiment_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
    LABELS "no_sanitizer;cost")
endif()

# The connector, hand-eye and arm-experiment commands (issue 5).
vdock_add_test(cli_arm_test SOURCES cli_arm_test.cc DEPS vdock_core opencv_imgcodecs)
target_compile_definitions(cli_arm_test PRIVATE VDOCK_BINARY="$<TARGET_FILE:vdock>")
add_dependencies(cli_arm_test vdock)
target_include_directories(cli_arm_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# vdock calibrate-stereo on OpenCV's stereo sample, and estimate on live GStreamer streams
# (issue 17).
vdock_add_test(cli_calibration_test SOURCES cli_calibration_test.cc DEPS vdock_core)
target_compile_definitions(cli_calibration_test PRIVATE VDOCK_BINARY="$<TARGET_FILE:vdock>")
add_dependencies(cli_calibration_test vdock)
target_include_directories(cli_calibration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
vdock_add_test(cli_live_test SOURCES cli_live_test.cc
  DEPS vdock_core opencv_imgcodecs opencv_videoio Threads::Threads)
target_compile_definitions(cli_live_test PRIVATE VDOCK_BINARY="$<TARGET_FILE:vdock>")
add_dependencies(cli_live_test vdock)
target_include_directories(cli_live_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# MAVLink end to end (issue 17): vdock sim-vehicle and vdock dock --vehicle mavlink:... in two
# processes over localhost UDP on the wall clock, and node-mavlink's decoding of vdock's
# traffic. Labelled no_sanitizer (and wallclock): the two processes dock on the wall clock at
# the camera's frame rate, which the sanitizer build (rendering and estimating 5-10x slower)
# cannot keep, so test.sh runs it in the Release stage only (the codec, link, vehicle and
# live-loop unit tests with real sockets do run in the sanitizer stage).
if(VDOCK_BUILD_TESTS AND NOT VDOCK_SANITIZE)
  include(GoogleTest)
  add_executable(mavlink_e2e_test mavlink_e2e_test.cc)
  target_link_libraries(mavlink_e2e_test PRIVATE vdock_core opencv_imgcodecs GTest::gtest
    GTest::gtest_main)
  target_compile_definitions(mavlink_e2e_test PRIVATE VDOCK_BINARY="$<TARGET_FILE:vdock>"
    VDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(mavlink_e2e_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(mavlink_e2e_test vdock)
  gtest_discover_tests(mavlink_e2e_test DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 180 LABELS "no_sanitizer;wallclock;mavlink")
endif()
# Sharded experiments end to end: --shard / --jobs / merge against the unsharded run, and
# the same through a one-host Slurm cluster (scripts/slurm-local.sh). Labelled no_sanitizer
# (and cost): they run whole docking and accuracy sweeps 2-4 times each (~50 s in Release,
# ~5x that under the sanitizers), so test.sh runs them in the Release stage only; the code
# they drive runs in both stages through its own tests (experiment_test's ShardMerge.* and
# the runner tests, cli_test's quick docking-sweep).
if(VDOCK_BUILD_TESTS AND NOT VDOCK_SANITIZE)
  include(GoogleTest)
  add_executable(cli_shard_test cli_shard_test.cc)
  target_link_libraries(cli_shard_test PRIVATE vdock_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(cli_shard_test PRIVATE VDOCK_BINARY="$<TARGET_FILE:vdock>"
    VDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cli_shard_test vdock)
  target_include_directories(cli_shard_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(cli_shard_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
    LABELS "no_sanitizer;cost")
endif()
