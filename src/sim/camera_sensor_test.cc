// The sensor's noise: its generator's moments and tails, and the noise a flat field
// shows in the 8-bit image against the shot + read noise model pushed through the ADC
// and the sRGB curve.

#include "sim/camera_sensor.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/testing.h"

namespace vdock::sim {
namespace {

// Flat field of mu_e electrons per value, exposed with noise (10 ms, gain 1).
cv::Mat noisyFlatField(const CameraSensor& sensor, double mu_e, int rows, int cols, uint64_t seed) {
  const SensorModel& m = sensor.model();
  const double per_cd = m.electrons_per_cdm2_ms * 10.0;
  cv::Mat flat(rows, cols, CV_32FC3, cv::Scalar::all(mu_e / per_cd)), img;
  sensor.expose(flat, Exposure{10.0, 1.0}, true, seed, &img);
  return img;
}

TEST(CameraSensorNoise, RowsAndSeedsGetIndependentNoiseTheSameSeedTheSame) {
  const CameraSensor sensor;
  const uint64_t seed = vdock::testing::seedFromTestName();
  const cv::Mat a = noisyFlatField(sensor, 3000.0, 400, 640, seed);
  const cv::Mat b = noisyFlatField(sensor, 3000.0, 400, 640, seed);
  const cv::Mat c = noisyFlatField(sensor, 3000.0, 400, 640, seed + 1);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // Correlation of the noise between neighbouring rows, and between two seeds.
  const auto correlation = [](const cv::Mat& x, const cv::Mat& y) {
    cv::Mat xf, yf;
    x.reshape(1, 1).convertTo(xf, CV_64F);
    y.reshape(1, 1).convertTo(yf, CV_64F);
    xf -= cv::mean(xf)[0];
    yf -= cv::mean(yf)[0];
    return xf.dot(yf) / std::sqrt(xf.dot(xf) * yf.dot(yf));
  };
  double worst_rows = 0;
  for (int y = 0; y + 1 < a.rows; y += 7)
    worst_rows = std::max(worst_rows, std::abs(correlation(a.row(y), a.row(y + 1))));
  EXPECT_LT(worst_rows, 0.1);  // 1920 values a row: |r| of independent rows < ~0.07
  EXPECT_LT(std::abs(correlation(a, c)), 0.01);
}

// Model: electrons N(mu, mu + read^2), code = round(k * e) clipped, 8 bit = sRGB(code).
double modelStdDn(const SensorModel& m, double mu_e, double k_dn, const std::vector<int>& lut,
                  double* mean_out) {
  const double sigma = std::sqrt(mu_e + m.read_noise_e * m.read_noise_e);
  double p_sum = 0, s1 = 0, s2 = 0;
  for (int code = 0; code <= m.adc_max; ++code) {
    const double lo = (code - 0.5) / k_dn, hi = (code + 0.5) / k_dn;
    const double p = 0.5 * (std::erf((hi - mu_e) / (sigma * std::sqrt(2.0))) -
                            std::erf((lo - mu_e) / (sigma * std::sqrt(2.0))));
    p_sum += p, s1 += p * lut[code], s2 += p * lut[code] * lut[code];
  }
  *mean_out = s1 / p_sum;
  return std::sqrt(s2 / p_sum - (s1 / p_sum) * (s1 / p_sum));
}

TEST(CameraSensorNoise, FlatFieldNoiseMatchesShotPlusReadNoiseThroughTheAdcAndSrgb) {
  const CameraSensor sensor;
  const SensorModel& m = sensor.model();
  // The sensor's own 8-bit value per ADC code, read back from noise-free exposures.
  const Exposure e{10.0, 1.0};
  const double k_dn = e.gain * m.adc_max / m.full_well_e;
  const double per_cd = m.electrons_per_cdm2_ms * e.exposure_ms;
  std::vector<int> lut(m.adc_max + 1);
  for (int code = 0; code <= m.adc_max; ++code) {
    const float rad = static_cast<float>(code / k_dn / per_cd);
    uint8_t out[3];
    const float in[3] = {rad, rad, rad};
    sensor.exposeRow(in, 3, e, false, 0, out);
    lut[code] = out[0];
  }
  for (const double mu_e : {30.0, 400.0, 3000.0}) {
    const cv::Mat img = noisyFlatField(sensor, mu_e, 200, 200, vdock::testing::seedFromTestName());
    cv::Scalar mean, sd;
    cv::meanStdDev(img.reshape(1), mean, sd);
    double model_mean;
    const double model_sd = modelStdDn(m, mu_e, k_dn, lut, &model_mean);
    EXPECT_NEAR(mean[0], model_mean, 0.02 * model_mean + 0.05) << mu_e << " e-";
    EXPECT_NEAR(sd[0], model_sd, 0.03 * model_sd) << mu_e << " e-";
  }
}

}  // namespace
}  // namespace vdock::sim
