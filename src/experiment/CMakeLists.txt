# Experiments: sweeps that render, estimate and score against the simulator's truth.
# The accuracy sweep of issue 3 (vdock experiment accuracy).
set(VDOCK_ACCURACY_SOURCES accuracy_sweep.cc)
set(VDOCK_ACCURACY_TESTS accuracy_sweep_test.cc apriltag_estimator_test.cc)

vdock_add_library(vdock_experiment SOURCES ${VDOCK_ACCURACY_SOURCES}
  DEPS vdock_sim vdock_estimate vdock_geometry vdock_core opencv_core)
vdock_add_test(experiment_test SOURCES ${VDOCK_ACCURACY_TESTS} DEPS vdock_experiment)
