#include "sim/apriltag_bitmap.h"

#include <cstdlib>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "core/error.h"

namespace vdock::sim {

cv::Mat aprilTagBitmap(const std::string& family, int id) {
  if (family != "tag36h11") throw InputError("apriltag", "family", "only tag36h11 is supported");
  apriltag_family_t* tf = tag36h11_create();
  if (id < 0 || static_cast<uint32_t>(id) >= tf->ncodes) {
    tag36h11_destroy(tf);
    throw InputError("apriltag", "id", "outside the tag36h11 family (0..586)");
  }
  image_u8_t* im = apriltag_to_image(tf, static_cast<uint32_t>(id));
  cv::Mat out(im->height, im->width, CV_8U);
  for (int y = 0; y < im->height; ++y)
    for (int x = 0; x < im->width; ++x) out.at<uint8_t>(y, x) = im->buf[y * im->stride + x];
  // image_u8_destroy lives in libapriltag-utils; it is free(buf) + free(im).
  free(im->buf);
  free(im);
  tag36h11_destroy(tf);
  return out;
}

}  // namespace vdock::sim
