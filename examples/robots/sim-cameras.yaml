# A print on `mmprint sim`'s link that sees with the simulator's cameras: their frames come as
# MJPEG over HTTP, read by the same capture code (cv::VideoCapture through FFmpeg) as a real
# robot's USB cameras would be.
#   mmprint sim --pty-link robot.pty
#   mmprint print part.gcode --port robot.pty --config examples/robots/sim-cameras.yaml
# (http://127.0.0.1:8090/ in a browser shows both cameras.) For real cameras, name them here
# instead: a V4L2 device index ("0"), a video file, or a camera's own stream URL.
vision:
  cameras:
    left:
      source: "http://127.0.0.1:8090/left.mjpg"
    right:
      source: "http://127.0.0.1:8090/right.mjpg"
