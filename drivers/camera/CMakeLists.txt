# The cameras through cv::VideoCapture. videoio loads FFmpeg and GStreamer (measured: +63 MB
# and 170 ms before main): only mmprint-vision and the tests link this.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_package(Threads REQUIRED)
mmprint_library(camera
  src/video_frames.cpp
  PUBLIC mmprint::vision mmprint::core opencv_core opencv_videoio Threads::Threads
  PRIVATE opencv_imgproc fmt::fmt)
