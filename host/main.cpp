// mmprint: the host program of a mobile 3D printer. The command line is host/command_line.cpp;
// the commands are in host/src. No OpenCV here: the commands that need the cameras hand
// themselves over to mmprint-vision (host/vision_main.cpp).
#include "command_line.hpp"

int main(int argc, char** argv) { return mmprint::host::run_command_line(argc, argv, {}); }
