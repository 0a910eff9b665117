# The simulated cameras' images (OpenCV drawing), and `mmprint sim`'s MJPEG streams of them
# (Boost.Asio, imgcodecs' JPEG): only what renders or serves them links this.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
mmprint_library(sim_camera
  src/camera_renderer.cpp
  src/camera_stream.cpp
  src/chessboard_views.cpp
  src/mjpeg_server.cpp
  src/sim_frames.cpp
  PUBLIC mmprint::vision mmprint::sim mmprint::core opencv_core Threads::Threads
  PRIVATE opencv_imgproc opencv_imgcodecs fmt::fmt Boost::headers)
