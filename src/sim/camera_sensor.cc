#include "sim/camera_sensor.h"
#include "sim/avx2_clones.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace vdock::sim {

namespace {
constexpr int kNormalTableSize = 1 << 21;  // > 3 * 640 * 480, so a frame never repeats itself

// ADC codes of m values with shot + read noise (standard normal deviates z): a loop the
// compiler vectorises, 8 wide where the CPU has AVX2 (no FMA, so both versions give the
// same codes). Measured: 0.49 against 0.68 ms CPU per 640x480 image.
VDOCK_AVX2_CLONES
void noisyCodes(const float* __restrict s, const float* __restrict z, int m, float to_e,
                float read2, float full_well, float k_dn, float adc_max, int32_t* __restrict code) {
  for (int i = 0; i < m; ++i) {
    const float el = s[i] * to_e;
    const float noisy = std::min(el + std::sqrt(el + read2) * z[i], full_well);
    code[i] = static_cast<int32_t>(std::clamp(noisy * k_dn + 0.5f, 0.0f, adc_max));
  }
}

// dst[i] = lut[code[i]] for m codes, the table widened to 32 bits so that the AVX2 clone
// can gather 8 entries at a time.
VDOCK_AVX2_CLONES
void lookUpCodes(const int32_t* __restrict code, int m, const int32_t* __restrict lut,
                 uint8_t* __restrict dst) {
  for (int i = 0; i < m; ++i) dst[i] = static_cast<uint8_t>(lut[code[i]]);
}

double srgbEncode(double v) {
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}
}  // namespace

Exposure autoExposure(const SensorModel& s, double mean_radiance) {
  Exposure e;
  const double target_e = s.ae_target * s.full_well_e;
  const double per_ms = std::max(mean_radiance, 1e-9) * s.electrons_per_cdm2_ms;
  e.exposure_ms = std::clamp(target_e / per_ms, s.min_exposure_ms, s.max_exposure_ms);
  e.gain = std::clamp(target_e / (per_ms * e.exposure_ms), 1.0, s.max_gain);
  return e;
}

CameraSensor::CameraSensor(SensorModel model) : model_(model) {
  srgb_lut_.resize(model_.adc_max + 1);
  for (int i = 0; i <= model_.adc_max; ++i)
    srgb_lut_[i] = static_cast<int32_t>(
        std::lround(255.0 * srgbEncode(static_cast<double>(i) / model_.adc_max)));
  std::mt19937_64 rng(0x5eed1288);
  std::normal_distribution<float> n01(0.0f, 1.0f);
  normal_table_.resize(kNormalTableSize);
  for (auto& v : normal_table_) v = n01(rng);
}

size_t CameraSensor::noiseOffset(uint64_t seed, size_t n_values) const {
  std::mt19937_64 rng(seed);
  return rng() % (normal_table_.size() - n_values);
}

void CameraSensor::exposeRow(const float* src, int n, const Exposure& e, bool noise,
                             size_t noise_offset, uint8_t* dst) const {
  const float to_e = static_cast<float>(model_.electrons_per_cdm2_ms * e.exposure_ms);
  const float full_well = static_cast<float>(model_.full_well_e);
  // ADC code per electron: the ADC spans the full well at gain 1.
  const float k_dn = static_cast<float>(e.gain * model_.adc_max / model_.full_well_e);
  const float read2 = static_cast<float>(model_.read_noise_e * model_.read_noise_e);
  const float adc_max = static_cast<float>(model_.adc_max);
  const int32_t* lut = srgb_lut_.data();
  const float* z = normal_table_.data() + noise_offset;
  // Two passes over chunks: the arithmetic, then the table look-up (lookUpCodes).
  constexpr int kChunk = 512;
  int32_t code[kChunk];
  for (int start = 0; start < n; start += kChunk) {
    const int m = std::min(kChunk, n - start);
    const float* s = src + start;
    if (noise) {
      noisyCodes(s, z + start, m, to_e, read2, full_well, k_dn, adc_max, code);
    } else {
      for (int i = 0; i < m; ++i) {
        const float el = std::min(s[i] * to_e, full_well);
        code[i] = static_cast<int32_t>(std::clamp(el * k_dn + 0.5f, 0.0f, adc_max));
      }
    }
    lookUpCodes(code, m, lut, dst + start);
  }
}

void CameraSensor::expose(const cv::Mat& radiance, const Exposure& e, bool noise, uint64_t seed,
                          cv::Mat* out_8u) const {
  CV_Assert(radiance.type() == CV_32FC3 && radiance.isContinuous());
  out_8u->create(radiance.size(), CV_8UC3);
  const int n = static_cast<int>(radiance.total() * 3);
  exposeRow(radiance.ptr<float>(), n, e, noise, noise ? noiseOffset(seed, n) : 0,
            out_8u->ptr<uint8_t>());
}

}  // namespace vdock::sim
