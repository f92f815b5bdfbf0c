#include "vision/label_map.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/testing.h"
#include "vision/color_blobs.h"

namespace vdock {
namespace {

const ColorClass kRed = *defaultColorClass("red");
const ColorClass kGreen = *defaultColorClass("green");
const ColorClass kBlue = *defaultColorClass("blue");

TEST(ColorClassifier, SaturatedPrimariesBelongToTheirClassOnly) {
  EXPECT_NEAR(ColorClassifier::membership(kRed, 220, 20, 20), 1.0, 1e-9);
  EXPECT_NEAR(ColorClassifier::membership(kRed, 20, 220, 20), 0.0, 1e-9);
  EXPECT_NEAR(ColorClassifier::membership(kGreen, 20, 220, 20), 1.0, 1e-9);
  EXPECT_NEAR(ColorClassifier::membership(kBlue, 20, 60, 220), 1.0, 1e-9);
  EXPECT_NEAR(ColorClassifier::membership(kBlue, 220, 20, 20), 0.0, 1e-9);
}

TEST(ColorClassifier, GreyDarkAndWashedOutPixelsHaveNoColour) {
  for (const auto& c : {kRed, kGreen, kBlue}) {
    EXPECT_EQ(ColorClassifier::membership(c, 128, 128, 128), 0.0);
    EXPECT_EQ(ColorClassifier::membership(c, 5, 2, 2), 0.0);        // below min_value
    EXPECT_EQ(ColorClassifier::membership(c, 250, 240, 240), 0.0);  // saturated to white
  }
}

TEST(ColorClassifier, HueWindowFallsOffLinearlyAtTheEdge) {
  // Hue 26 deg lies between half (17.5) and full (35) half-width of red's window.
  const double m = ColorClassifier::membership(kRed, 255, 255 * 26.0 / 60.0, 0);
  EXPECT_NEAR(m, 1.0 - (26.0 - 17.5) / 17.5, 1e-2);
}

TEST(ColorClassifier, TableAgreesWithExactMembership) {
  const ColorClassifier table({kRed, kGreen, kBlue});
  for (int r = 0; r < 256; r += 17)
    for (int g = 0; g < 256; g += 17)
      for (int b = 0; b < 256; b += 17) {
        const uint8_t* e = table.entry(ColorClassifier::quantise(r), ColorClassifier::quantise(g),
                                       ColorClassifier::quantise(b));
        // The table is quantised; it must agree on confident labels.
        const double exact = ColorClassifier::membership(kRed, r, g, b);
        if (exact > 0.95) {
          EXPECT_GT(e[0], 150) << r << "," << g << "," << b;
        }
        if (exact == 0.0 && r < 100) {
          EXPECT_LT(e[0], 120) << r << "," << g << "," << b;
        }
      }
}

cv::Mat scene(cv::Scalar background, cv::Scalar disk, int radius) {
  cv::Mat img(120, 160, CV_8UC3, background);
  cv::circle(img, {80, 60}, radius, disk, cv::FILLED, cv::LINE_AA);
  return img;
}

TEST(LabelMap, RedDiskIsLabelledAndBackgroundIsNot) {
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMap map;
  computeLabelMap(scene({60, 70, 60}, {30, 30, 220}, 15), cls, {}, &map);
  EXPECT_GT(map.at(80, 60, 0), 240);
  EXPECT_EQ(map.at(10, 10, 0), 0);
  EXPECT_EQ(map.at(80, 60, 1), 0);
  const auto blobs = findColorBlobs(map, 0);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].center_px.x(), 80.0, 0.1);
  EXPECT_NEAR(blobs[0].center_px.y(), 60.0, 0.1);
  EXPECT_NEAR(blobs[0].radius_px, 15.0, 1.5);
}

TEST(LabelMap, WhiteBalanceRemovesAWaterCast) {
  // A blue-green cast (strong G and B background) turns a dim red sphere brownish;
  // grey-world balancing restores it.
  const ColorClassifier cls({kRed, kGreen, kBlue});
  const cv::Mat img = scene({150, 140, 50}, {90, 85, 100}, 15);
  LabelMap balanced, raw;
  LabelMapOptions on;
  on.dehaze = false;  // the veil subtraction alone would restore this red too
  computeLabelMap(img, cls, on, &balanced);
  LabelMapOptions off = on;
  off.white_balance = false;
  computeLabelMap(img, cls, off, &raw);
  EXPECT_GT(balanced.at(80, 60, 0), 200);
  EXPECT_LT(raw.at(80, 60, 0), balanced.at(80, 60, 0));
  EXPECT_GT(balanced.gain_bgr[2], 1.4);
}

// A frame of veiling light (turbid water by day) with a sphere whose colour the veil
// has washed out to a saturation below the class's minimum.
cv::Mat veiledScene() { return scene({110, 118, 120}, {110, 118, 150}, 15); }

TEST(LabelMap, VeilSubtractionRestoresAWashedOutColour) {
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMap dehazed, raw;
  computeLabelMap(veiledScene(), cls, {}, &dehazed);
  LabelMapOptions off;
  off.dehaze = false;
  computeLabelMap(veiledScene(), cls, off, &raw);
  EXPECT_GT(dehazed.veil_fraction, 0.85);
  EXPECT_GT(dehazed.at(80, 60, 0), 200);
  EXPECT_LT(raw.at(80, 60, 0), 60);
  EXPECT_EQ(dehazed.at(10, 10, 0), 0);  // the veil itself carries no colour
  EXPECT_EQ(dehazed.at(10, 10, 2), 0);
}

TEST(LabelMap, FrameWithADarkObjectIsNotDehazed) {
  cv::Mat img = veiledScene();
  img(cv::Rect(10, 10, 20, 20)).setTo(cv::Scalar(8, 8, 8));  // a near object, little veil
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMap map;
  computeLabelMap(img, cls, {}, &map);
  EXPECT_LT(map.veil_fraction, 0.05);
}

TEST(LabelMap, VeilSubtractionIsLimitedByTheFramesNoise) {
  cv::Mat img = veiledScene(), noise(img.size(), CV_16SC3);
  cv::RNG rng(static_cast<uint64_t>(testing::seedFromTestName()));
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 6.0);
  cv::Mat noisy;
  img.convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(noisy, CV_8UC3);
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMap map;
  computeLabelMap(noisy, cls, {}, &map);
  // 6 levels of noise at ~118 are ~11 % of the veil in linear light: at most
  // 1 - 0.11 / 0.2 of it may be subtracted.
  EXPECT_GT(map.veil_fraction, 0.2);
  EXPECT_LT(map.veil_fraction, 0.55);
}

TEST(LabelMap, ClippedLightSourcesStopTheVeilSubtraction) {
  cv::Mat img = veiledScene();
  cv::circle(img, {40, 60}, 12, cv::Scalar(120, 130, 255), cv::FILLED);  // a glowing LED core
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMap map;
  computeLabelMap(img, cls, {}, &map);
  EXPECT_EQ(map.veil_fraction, 0.0);
}

TEST(LabelMap, BrightnessMarksGlowOverDarkBackgroundOnly) {
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMap map;
  computeLabelMap(scene({10, 12, 10}, {200, 200, 255}, 15), cls, {}, &map);
  EXPECT_EQ(map.at(80, 60, map.brightness_channel), 255);
  EXPECT_EQ(map.at(5, 5, map.brightness_channel), 0);
  // Nothing brighter than the background: the brightness map is empty.
  computeLabelMap(cv::Mat(120, 160, CV_8UC3, cv::Scalar(90, 90, 90)), cls, {}, &map);
  EXPECT_EQ(map.at(80, 60, map.brightness_channel), 0);
}

TEST(LabelMap, BilinearSampleInterpolatesAndHasGradient) {
  const ColorClassifier cls({kRed});
  cv::Mat img(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  img.colRange(5, 10).setTo(cv::Scalar(0, 0, 255));
  LabelMap map;
  LabelMapOptions o;
  o.white_balance = false;
  computeLabelMap(img, cls, o, &map);
  float du, dv;
  EXPECT_NEAR(map.sample(4.5, 5.0, 0, &du, &dv), 0.5, 1e-3);
  EXPECT_NEAR(du, 1.0, 1e-3);
  EXPECT_NEAR(dv, 0.0, 1e-6);
  EXPECT_EQ(map.sample(-3, 5, 0), 0.f);
}

// A clipped LED as a camera sees it: in linear light a disc of radius 12 px at 3x the
// sensor's full scale with a glow falling off outside it (scale 4 px; none if !glow),
// the LED's colour (B, G, R) = (0.5, 1, 0.15) (a green LED also lights the blue
// pixels), over a dark blue-green background; clipped at full scale, sRGB-encoded. Its
// core clips to cyan-white.
cv::Mat clippedGreenLed(bool glow) {
  cv::Mat img(240, 320, CV_8UC3);
  const double led[3] = {0.5, 1.0, 0.15}, bg[3] = {0.02, 0.015, 0.003};
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double r = std::hypot(x - 80.0, y - 60.0);
      const double i = r < 12.0 ? 3.0 : (glow ? 0.6 * std::exp(-(r - 12.0) / 4.0) : 0.0);
      for (int c = 0; c < 3; ++c) {
        const double l = std::min(1.0, bg[c] + led[c] * i);
        img.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uint8_t>(
            255.0 * (l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055));
      }
    }
  return img;
}

TEST(LabelMap, ClippedCoreTakesItsHalosColour) {
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMapOptions o;
  o.white_balance = false;
  LabelMap map;
  computeLabelMap(clippedGreenLed(true), cls, o, &map);
  EXPECT_GT(map.at(80, 60, 1), 150);  // green, from the glow
  EXPECT_EQ(map.at(80, 60, 0), 0);    // not red
  EXPECT_LT(map.at(80, 60, 2), 60);   // nor blue
  // Without the pass the core has no green.
  o.clipped_core_colour = false;
  computeLabelMap(clippedGreenLed(true), cls, o, &map);
  EXPECT_LT(map.at(80, 60, 1), 60);
}

TEST(LabelMap, ClippedCoreWithoutColouredHaloKeepsItsOwnLabels) {
  const ColorClassifier cls({kRed, kGreen, kBlue});
  LabelMap with, without;
  LabelMapOptions on, off;
  on.white_balance = off.white_balance = false;
  off.clipped_core_colour = false;
  computeLabelMap(clippedGreenLed(false), cls, on, &with);
  computeLabelMap(clippedGreenLed(false), cls, off, &without);
  for (int c = 0; c < 3; ++c) EXPECT_LE(with.at(80, 60, c), without.at(80, 60, c) + 40) << c;
}

TEST(LabelMapOptions, ValidateNamesTheField) {
  LabelMapOptions o;
  EXPECT_EQ(o.validate(), "");
  o.clip_level = 0;
  EXPECT_EQ(o.validate().rfind("clip_level", 0), 0u);
  o = {};
  o.max_clipped_area_fraction = 0;
  EXPECT_EQ(o.validate().rfind("max_clipped_area_fraction", 0), 0u);
}

}  // namespace
}  // namespace vdock
