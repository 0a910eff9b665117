# The simulated cameras' images (OpenCV drawing): only what renders or serves them links this.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
mmprint_library(sim_camera
  src/camera_renderer.cpp
  src/sim_frames.cpp
  PUBLIC mmprint::vision mmprint::sim mmprint::core opencv_core
  PRIVATE opencv_imgproc)
