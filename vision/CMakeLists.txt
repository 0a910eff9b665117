# vision/: the targets in the images, the stereo pair's geometry, the platform's pose.
# OpenCV's core, imgproc and calib3d only (not videoio: capture is in drivers/camera).
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
mmprint_library(vision
  src/calibration.cpp
  src/camera_pose_source.cpp
  src/disc_detector.cpp
  src/stereo_pose.cpp
  src/stereo_rig.cpp
  src/thesis_stereo.cpp
  PUBLIC mmprint::core opencv_core Eigen3::Eigen
  PRIVATE opencv_imgproc opencv_calib3d fmt::fmt)
target_include_directories(mmprint_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
