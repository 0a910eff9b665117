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
if(MMPRINT_SANITIZE)
  # UndefinedBehaviorSanitizer's vptr check reads a vtable through a pipe, which it cannot
  # open while the process has no descriptor left -- the very state the server's accept
  # back-off is tested in (test_camera.cpp, ExhaustedDescriptors...): there it reports every
  # member call on a shared_ptr's control block, an Asio service or a fmt buffer as a call
  # on an invalid object, as often as its type cache misses. This file goes without it.
  set_source_files_properties(src/mjpeg_server.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
