#include "io/image_source.h"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/testing.h"

namespace vdock {
namespace {

cv::Mat frame(int value) { return cv::Mat(48, 64, CV_8UC3, cv::Scalar(value, value, value)); }

TEST(ImageSource, SingleImageYieldsOneFrame) {
  const auto dir = testing::scratchDir();
  cv::imwrite((dir / "a.png").string(), frame(10));
  auto src = openImageSource((dir / "a.png").string(), "--left");
  SourceFrame f;
  ASSERT_TRUE(src->next(&f));
  EXPECT_EQ(f.bgr.at<cv::Vec3b>(0, 0)[0], 10);
  EXPECT_FALSE(src->next(&f));
}

TEST(ImageSource, SequenceReportsAGapAsAMissingFrame) {
  const auto dir = testing::scratchDir();
  for (int i : {3, 4, 6}) {
    char name[32];
    std::snprintf(name, sizeof name, "L_%04d.png", i);
    cv::imwrite((dir / name).string(), frame(i));
  }
  auto src = openImageSource((dir / "L_%04d.png").string(), "--left");
  EXPECT_EQ(src->frameCount(), 4);
  SourceFrame f;
  std::vector<int> seen;
  std::vector<bool> missing;
  while (src->next(&f)) {
    seen.push_back(f.index);
    missing.push_back(f.missing);
  }
  EXPECT_EQ(seen, (std::vector<int>{3, 4, 5, 6}));
  EXPECT_EQ(missing, (std::vector<bool>{false, false, true, false}));
}

TEST(ImageSource, VideoFileIsReadFrameByFrame) {
  const auto dir = testing::scratchDir();
  const std::string path = (dir / "v.avi").string();
  cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, {64, 48});
  ASSERT_TRUE(w.isOpened());
  for (int i = 0; i < 5; ++i) w.write(frame(40 * i));
  w.release();
  auto src = openImageSource(path, "--left");
  SourceFrame f;
  int n = 0;
  while (src->next(&f)) {
    EXPECT_FALSE(f.missing);
    EXPECT_NEAR(f.bgr.at<cv::Vec3b>(10, 10)[1], 40 * n, 8);
    ++n;
  }
  EXPECT_EQ(n, 5);
}

TEST(ImageSource, BadSourcesFailWithTheirName) {
  const auto dir = testing::scratchDir();
  EXPECT_THROW(openImageSource((dir / "none.png").string(), "--left"), InputError);
  EXPECT_THROW(openImageSource((dir / "L_%04d.png").string(), "--left"), InputError);
  EXPECT_THROW(openImageSource("camera:x", "--left"), InputError);
  std::ofstream(dir / "bad.png") << "not a png";
  auto src = openImageSource((dir / "bad.png").string(), "--left");
  SourceFrame f;
  try {
    src->next(&f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos);
  }
}

TEST(ImageSource, GreyAndSixteenBitImagesBecomeBgr8) {
  const auto dir = testing::scratchDir();
  cv::imwrite((dir / "g.png").string(), cv::Mat(8, 8, CV_8U, cv::Scalar(77)));
  cv::imwrite((dir / "w.png").string(), cv::Mat(8, 8, CV_16UC3, cv::Scalar(257 * 9, 0, 0)));
  const cv::Mat g = readImageBgr((dir / "g.png").string());
  EXPECT_EQ(g.type(), CV_8UC3);
  EXPECT_EQ(g.at<cv::Vec3b>(0, 0)[2], 77);
  EXPECT_EQ(readImageBgr((dir / "w.png").string()).at<cv::Vec3b>(0, 0)[0], 9);
}

}  // namespace
}  // namespace vdock
