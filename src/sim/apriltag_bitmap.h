#pragma once
// The cell bitmap of an AprilTag, from the AprilTag 3 library (BSD-2): for tag36h11 a
// 10 x 10 image whose outer ring of cells is white and the next ring black (the tag
// "size" of AprilTag's pose is the edge of that black square, 8 cells).

#include <string>

#include <opencv2/core.hpp>

namespace vdock::sim {

// CV_8U, one pixel per cell, 0 = black, 255 = white. Throws InputError for an unknown
// family or an id outside it.
cv::Mat aprilTagBitmap(const std::string& family, int id);

}  // namespace vdock::sim
