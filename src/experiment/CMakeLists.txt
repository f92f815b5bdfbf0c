vdock_add_library(vdock_experiment SOURCES rendered_stereo_perception.cc gnuplot_plot.cc
  docking_plots.cc docking_summary.cc docking_video.cc
  DEPS vdock_control vdock_sim vdock_estimate vdock_io opencv_videoio)
vdock_add_test(experiment_test SOURCES rendered_docking_test.cc DEPS vdock_experiment)
