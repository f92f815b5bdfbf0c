# Experiments: runs that render, estimate and score against the simulator's truth.
# Closed-loop ROV docking on rendered images (vdock dock).
set(VDOCK_DOCKING_SOURCES rendered_stereo_perception.cc gnuplot_plot.cc docking_plots.cc
  docking_summary.cc docking_video.cc docking_trials.cc)
# Seed experiments on the still marker (fitness-turbidity, led-current, led-optimize).
set(VDOCK_RECOGNITION_SOURCES marker_recognition.cc fitness_turbidity.cc led_current.cc
  led_optimize.cc)
set(VDOCK_DOCKING_TESTS rendered_docking_test.cc marker_recognition_test.cc)
# The accuracy sweep of issue 3 (vdock experiment accuracy).
set(VDOCK_ACCURACY_SOURCES accuracy_sweep.cc)
set(VDOCK_ACCURACY_TESTS accuracy_sweep_test.cc apriltag_estimator_test.cc)

vdock_add_library(vdock_experiment SOURCES ${VDOCK_DOCKING_SOURCES} ${VDOCK_ACCURACY_SOURCES}
  ${VDOCK_RECOGNITION_SOURCES}
  DEPS vdock_control vdock_sim vdock_estimate vdock_io vdock_geometry vdock_core opencv_core
       opencv_videoio)
vdock_add_test(experiment_test SOURCES ${VDOCK_DOCKING_TESTS} ${VDOCK_ACCURACY_TESTS}
  DEPS vdock_experiment)
