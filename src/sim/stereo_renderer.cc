#include "sim/stereo_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include <time.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/apriltag_bitmap.h"
#include "sim/avx2_clones.h"
#include "sim/forward_scatter.h"
#include "sim/led_model.h"

namespace vdock::sim {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kRangeTableSize = 2048;
constexpr int kDepthTableSize = 256;
// The forward-scatter blurs' resolutions relative to the renderer's half resolution.
constexpr int kNarrowReduction = 2, kWideReduction = 4;  // accumulateReducedRow: 2 or 4
// The lamp's backscatter integral starts where its beam enters the camera's view.
constexpr double kLampOverlapStartMm = 100.0;
// Radiance of the water surface seen from below: the sky through Snell's window, the
// pool by total internal reflection outside it (critical angle 48.6 deg): estimates.
constexpr double kSnellWindowCos = 0.661;
constexpr double kSkyTransmission = 0.9;

using Clock = std::chrono::steady_clock;
double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Channel order inside the renderer is B, G, R (OpenCV's); model arrays are R, G, B.
struct Bgr {
  float c[3] = {0, 0, 0};
  Bgr() = default;
  Bgr(float b, float g, float r) : c{b, g, r} {}
  static Bgr fromRgb(const Eigen::Array3d& rgb) {
    return Bgr(static_cast<float>(rgb[2]), static_cast<float>(rgb[1]), static_cast<float>(rgb[0]));
  }
  static Bgr fromRgb(const Eigen::Vector3d& rgb) { return fromRgb(Eigen::Array3d(rgb.array())); }
  Bgr operator*(float k) const { return Bgr(c[0] * k, c[1] * k, c[2] * k); }
  float& operator[](int i) { return c[i]; }
  float operator[](int i) const { return c[i]; }
};

inline uint32_t hash2(int a, int b) {
  uint32_t h = static_cast<uint32_t>(a) * 0x9E3779B1u ^ (static_cast<uint32_t>(b) * 0x85EBCA77u);
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  return h;
}

// Tiled albedo: tiles vary by +-6 % so the walls carry texture; grout lines between them
// (poolRowGeometry).

// The pool surfaces a background ray can end on.
enum PoolSurface : int32_t {
  kSkyWindow = 0,     // the water surface inside Snell's window
  kMirroredPool = 1,  // the water surface outside it (total internal reflection)
  kPoolFloor = 2,
  kWallX = 3,  // a wall across world x
  kWallY = 4,  // a wall across world y
};

// One view's frame constants for the background's per-pixel geometry, in the floats
// the shading uses.
struct PoolGeometry {
  float R[9];  // world-from-camera rotation, row-major
  float o[3], lo[3], hi[3];
  float hi_minus_o[3], lo_minus_o[3];  // hi - o, lo - o
  // The largest float <= kSnellWindowCos: for a float d_z, d_z > it iff d_z > kSnellWindowCos.
  float snell_cos;
  float surface_z, inv_depth_step, inv_range_step;
  // Floor [0] and walls [1]: 1 / tile (0 when plain), grout / tile, albedos (BGR).
  float inv_tile[2], grout[2];
  int32_t tiled[2];
  float albedo[2][3], grout_albedo[2][3];
};

// Lanes of the background's per-pixel geometry (GCC vector extensions: AVX2 where the
// CPU has it, two SSE halves otherwise).
constexpr int kLanes = 8;
typedef float LaneFloat __attribute__((vector_size(4 * kLanes)));
typedef int32_t LaneInt __attribute__((vector_size(4 * kLanes)));
typedef uint32_t LaneUint __attribute__((vector_size(4 * kLanes)));

// The background's geometry for n pixels (a multiple of kLanes) with camera-frame unit
// rays (rx, ry, rz): the range t to the pool surface it hits, which surface, its albedo
// (tiles and grout) and the bins of the depth and range tables. Every value is the same
// float arithmetic, in the same order, as the scalar per-pixel shading it replaces
// (Eigen's R * dc sums c0 + (c1 + c2)), so images are bit-identical.
VDOCK_AVX2_CLONES
void poolRowGeometry(const PoolGeometry& g, const float* rx, const float* ry, const float* rz,
                     int n, float* t_out, int32_t* surface, float* albedo_b, float* albedo_g,
                     float* albedo_r, int32_t* depth_bin, int32_t* range_bin) {
  // Broadcasts (written through references: a vector passed or returned by value would
  // change the ABI between the clones).
  const auto fill = [](float v, LaneFloat* r) {
    for (int k = 0; k < kLanes; ++k) (*r)[k] = v;
  };
  const auto fillInt = [](int32_t v, LaneInt* r) {
    for (int k = 0; k < kLanes; ++k) (*r)[k] = v;
  };
  LaneFloat inf, zero, one, half, tiny, lo0, lo1, snell, surface_z, inv_depth, inv_range;
  LaneFloat depth_max, range_max, shade_step, shade_base;
  LaneFloat R[9], hi_o[3], lo_o[3], o[3], inv_tile_k[2], grout_k[2], albedo_k[2][3],
      grout_albedo_k[2][3];
  LaneInt axis_code[3], surface_code[5], tiled_k[2];
  LaneUint abs_mask;
  fill(kInf, &inf), fill(0.0f, &zero), fill(1.0f, &one), fill(0.5f, &half), fill(1e-9f, &tiny);
  for (int k = 0; k < kLanes; ++k) abs_mask[k] = 0x7fffffffu;
  for (int k = 0; k < 9; ++k) fill(g.R[k], &R[k]);
  for (int a = 0; a < 3; ++a) {
    fill(g.hi_minus_o[a], &hi_o[a]), fill(g.lo_minus_o[a], &lo_o[a]), fill(g.o[a], &o[a]);
    fillInt(a, &axis_code[a]);
  }
  for (int k = 0; k < 5; ++k) fillInt(k, &surface_code[k]);
  fill(g.lo[0], &lo0), fill(g.lo[1], &lo1), fill(g.snell_cos, &snell);
  fill(g.surface_z, &surface_z), fill(g.inv_depth_step, &inv_depth);
  fill(g.inv_range_step, &inv_range);
  fill(static_cast<float>(kDepthTableSize - 1), &depth_max);
  fill(static_cast<float>(kRangeTableSize - 1), &range_max);
  fill(0.12f / 1023.0f, &shade_step), fill(0.94f, &shade_base);
  for (int k = 0; k < 2; ++k) {
    fill(g.inv_tile[k], &inv_tile_k[k]), fill(g.grout[k], &grout_k[k]);
    fillInt(g.tiled[k], &tiled_k[k]);
    for (int c = 0; c < 3; ++c)
      fill(g.albedo[k][c], &albedo_k[k][c]), fill(g.grout_albedo[k][c], &grout_albedo_k[k][c]);
  }
  for (int i = 0; i < n; i += kLanes) {
    LaneFloat cx, cy, cz;
    std::memcpy(&cx, rx + i, sizeof cx);
    std::memcpy(&cy, ry + i, sizeof cy);
    std::memcpy(&cz, rz + i, sizeof cz);
    const LaneFloat d[3] = {R[0] * cx + (R[1] * cy + R[2] * cz),
                            R[3] * cx + (R[4] * cy + R[5] * cz),
                            R[6] * cx + (R[7] * cy + R[8] * cz)};
    // Where the ray leaves the pool's box (an axis with |d| < 1e-9 is never the one).
    LaneFloat t = inf;
    LaneInt axis = axis_code[0];
    for (int a = 0; a < 3; ++a) {
      const LaneFloat q = (d[a] > zero ? hi_o[a] : lo_o[a]) / d[a];
      const LaneFloat abs_d = (LaneFloat)((LaneUint)d[a] & abs_mask);
      const LaneFloat ta = abs_d < tiny ? inf : q;
      const LaneInt closer = ta < t;
      axis = closer ? axis_code[a] : axis;
      t = closer ? ta : t;
    }
    t = t < one ? one : t;
    const LaneFloat px = o[0] + t * d[0], py = o[1] + t * d[1], pz = o[2] + t * d[2];
    const LaneInt horizontal = axis == 2;  // the floor or the water surface
    const LaneInt upward = d[2] > zero;
    const LaneInt wall = axis == 0 ? surface_code[kWallX] : surface_code[kWallY];
    const LaneInt water = d[2] > snell ? surface_code[kSkyWindow] : surface_code[kMirroredPool];
    const LaneInt s = horizontal ? (upward ? water : surface_code[kPoolFloor]) : wall;
    std::memcpy(surface + i, &s, sizeof s);
    // Tiles: floor in (x, y), walls in (along the wall, height). u, v >= 0 inside the
    // pool, so truncation is floor.
    const LaneFloat px_in = px - lo0, py_in = py - lo1;
    const LaneFloat u = (horizontal | (axis != 0)) ? px_in : py_in;
    const LaneFloat v = horizontal ? py_in : pz;
    const LaneFloat inv_tile = horizontal ? inv_tile_k[0] : inv_tile_k[1];
    const LaneFloat grout_fraction = horizontal ? grout_k[0] : grout_k[1];
    const LaneFloat fu = (u < zero ? zero : u) * inv_tile;
    const LaneFloat fv = (v < zero ? zero : v) * inv_tile;
    const LaneInt iu = __builtin_convertvector(fu, LaneInt);
    const LaneInt iv = __builtin_convertvector(fv, LaneInt);
    const LaneInt in_grout = (fu - __builtin_convertvector(iu, LaneFloat) < grout_fraction) |
                             (fv - __builtin_convertvector(iv, LaneFloat) < grout_fraction);
    // hash2(iu, iv)
    LaneUint h = ((LaneUint)iu * 0x9E3779B1u) ^ ((LaneUint)iv * 0x85EBCA77u);
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    const LaneFloat shade =
        shade_base + shade_step * __builtin_convertvector((LaneInt)(h & 1023u), LaneFloat);
    const LaneInt tiled = horizontal ? tiled_k[0] : tiled_k[1];
    float* albedo_out[3] = {albedo_b, albedo_g, albedo_r};
    for (int c = 0; c < 3; ++c) {
      const LaneFloat a = horizontal ? albedo_k[0][c] : albedo_k[1][c];
      const LaneFloat ga = horizontal ? grout_albedo_k[0][c] : grout_albedo_k[1][c];
      const LaneFloat finished = tiled ? (in_grout ? ga : a * shade) : a;
      std::memcpy(albedo_out[c] + i, &finished, sizeof finished);
    }
    // Table bins: FrameLight::downwelling's (clamped) and atRange's.
    const LaneFloat fd = (surface_z - pz) * inv_depth;
    const LaneFloat fd_clamped = fd < zero ? zero : (depth_max < fd ? depth_max : fd);
    const LaneInt db = __builtin_convertvector(fd_clamped + half, LaneInt);
    std::memcpy(depth_bin + i, &db, sizeof db);
    const LaneFloat fr = t * inv_range;
    const LaneInt rb = __builtin_convertvector((range_max < fr ? range_max : fr) + half, LaneInt);
    std::memcpy(range_bin + i, &rb, sizeof rb);
    std::memcpy(t_out + i, &t, sizeof t);
  }
}

// The frame's tables and constants poolRowLight reads.
struct PoolLightTables {
  const float* depth_table;  // E_d per depth bin, 3 channels (FrameLight)
  const float* range_table;  // 15 floats per range bin (FrameLight)
  float e_up[3];             // upwelling irradiance (BGR)
  float j_surface[2][3];     // radiance of the water surface: sky window, mirrored pool
  float inv_pi;
};

// The background's light without a lamp for n pixels (a multiple of kLanes) from
// poolRowGeometry's outputs: the radiance J of the pool surface each pixel sees, then
// per channel its direct signal with the veil (u = J T0 + B) and the sources of the
// narrow and wide forward scatter (J Tn, J Tw), written interleaved (BGR) for the first
// n_out pixels. The same float operations in the same order as the per-pixel loop in
// renderView (ambient irradiance ed up + e_up dn, J = albedo e / pi; the lamp's terms
// are +0 there without a lamp), so images are bit-identical.
VDOCK_AVX2_CLONES
void poolRowLight(const PoolLightTables& L, const int32_t* surface, const float* albedo_b,
                  const float* albedo_g, const float* albedo_r, const int32_t* depth_bin,
                  const int32_t* range_bin, int n, int n_out, float* u_out, float* n_out_row,
                  float* w_out) {
  const auto fill = [](float v, LaneFloat* r) {
    for (int k = 0; k < kLanes; ++k) (*r)[k] = v;
  };
  LaneFloat zero, one, half, inv_pi, e_up[3], j_sky[3], j_mirror[3];
  LaneInt floor_code, sky_code;
  fill(0.0f, &zero), fill(1.0f, &one), fill(0.5f, &half), fill(L.inv_pi, &inv_pi);
  for (int k = 0; k < kLanes; ++k) floor_code[k] = kPoolFloor, sky_code[k] = kSkyWindow;
  for (int c = 0; c < 3; ++c) {
    fill(L.e_up[c], &e_up[c]);
    fill(L.j_surface[kSkyWindow][c], &j_sky[c]);
    fill(L.j_surface[kMirroredPool][c], &j_mirror[c]);
  }
  const float* albedo_in[3] = {albedo_b, albedo_g, albedo_r};
  for (int i = 0; i < n; i += kLanes) {
    LaneInt s, db, rb;
    std::memcpy(&s, surface + i, sizeof s);
    std::memcpy(&db, depth_bin + i, sizeof db);
    std::memcpy(&rb, range_bin + i, sizeof rb);
    const LaneInt on_floor = s == floor_code;
    const LaneInt on_water = s < floor_code;
    // FrameLight::ambientAt with nz = 1 (floor) or 0 (walls): up = 0.5 (1 + nz), dn = 0.5 (1 - nz).
    const LaneFloat up = on_floor ? one : half, dn = on_floor ? zero : half;
    LaneFloat j[3];
    for (int c = 0; c < 3; ++c) {
      LaneFloat ed, a;
      for (int k = 0; k < kLanes; ++k) ed[k] = L.depth_table[db[k] * 3 + c];
      std::memcpy(&a, albedo_in[c] + i, sizeof a);
      const LaneFloat e = ed * up + e_up[c] * dn;
      const LaneFloat lit = a * e * inv_pi;
      j[c] = on_water ? (s == sky_code ? j_sky[c] : j_mirror[c]) : lit;
    }
    LaneFloat tr[12];
    for (int k = 0; k < kLanes; ++k) {
      const float* row = L.range_table + rb[k] * 15;
      for (int q = 0; q < 12; ++q) tr[q][k] = row[q];
    }
    LaneFloat u[3], ns[3], ws[3];
    for (int c = 0; c < 3; ++c) {
      u[c] = j[c] * tr[c] + tr[9 + c];
      ns[c] = j[c] * tr[3 + c];
      ws[c] = j[c] * tr[6 + c];
    }
    const int m = std::min(kLanes, n_out - i);
    for (int k = 0; k < m; ++k)
      for (int c = 0; c < 3; ++c) {
        const int o = 3 * (i + k) + c;
        u_out[o] = u[c][k];
        n_out_row[o] = ns[c][k];
        w_out[o] = ws[c][k];
      }
  }
}

// One half-resolution row of n BGR pixels widened 2x (out: 2n pixels) with bilinear
// weights 0.75 / 0.25 from a copy padded by one pixel on each side (p: n + 2 pixels), and
// the vertical blend of two widened rows (row = a + fy (b - a), m values): the upsampling
// of composeAndExpose, as loops the AVX2 clone runs 8 wide (no FMA: the same values).
VDOCK_AVX2_CLONES
void widenRow(const float* __restrict p, int n, float* __restrict out) {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      out[6 * i + c] = 0.75f * p[3 * (i + 1) + c] + 0.25f * p[3 * i + c];
      out[6 * i + 3 + c] = 0.75f * p[3 * (i + 1) + c] + 0.25f * p[3 * (i + 2) + c];
    }
}
VDOCK_AVX2_CLONES
void blendRows(const float* __restrict a, const float* __restrict b, float fy, int m,
               float* __restrict row) {
  for (int i = 0; i < m; ++i) row[i] = a[i] + fy * (b[i] - a[i]);
}

// poolRowGeometry's outputs for one row.
struct PoolRowBuffers {
  std::vector<float> t, albedo[3];  // albedo per channel, BGR
  std::vector<int32_t> surface, depth_bin, range_bin;
  void resize(int n) {
    for (auto* f : {&t, &albedo[0], &albedo[1], &albedo[2]}) f->resize(n);
    for (auto* i : {&surface, &depth_bin, &range_bin}) i->resize(n);
  }
};

// Adds k x the values of a row of n BGR pixels to the reduced row `out` (n_out pixels),
// each reduced pixel taking `factor` consecutive ones; pixels past n_out * factor go to
// the last.
template <int kFactor>
void accumulateReducedRowT(const float* row, int n, float k, float* out, int n_out) {
  const int full = std::min(n_out, n / kFactor);
  for (int xo = 0; xo < full; ++xo) {
    const float* r = row + 3 * kFactor * xo;
    for (int c = 0; c < 3; ++c) {
      float sum = 0;
      for (int j = 0; j < kFactor; ++j) sum += r[3 * j + c];
      out[3 * xo + c] += k * sum;
    }
  }
  for (int x = full * kFactor; x < n; ++x)
    for (int c = 0; c < 3; ++c) out[3 * (n_out - 1) + c] += k * row[3 * x + c];
}
void accumulateReducedRow(const float* row, int n, int factor, float k, float* out, int n_out) {
  if (factor == 2)
    accumulateReducedRowT<2>(row, n, k, out, n_out);
  else
    accumulateReducedRowT<4>(row, n, k, out, n_out);
}

// Unit rays (camera frame) through the pixels (scale * x + offset, scale * y + offset)
// of a w x h grid: the inverse of the camera's distortion, by OpenCV's iterative
// undistortion run to convergence (the same model PinholeCamera::project applies).
std::vector<float> rayTable(const PinholeCamera& cam, int w, int h, double scale, double offset) {
  cv::Mat uv(1, w * h, CV_64FC2), xy;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      uv.at<cv::Vec2d>(0, y * w + x) = cv::Vec2d(scale * x + offset, scale * y + offset);
  cv::Mat K(3, 3, CV_64F), D(1, 8, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K()(r, c);
  for (int i = 0; i < 8; ++i) D.at<double>(0, i) = cam.distortion().coeffs[i];
  cv::undistortPoints(uv, xy, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-12));
  std::vector<float> rays(static_cast<size_t>(w) * h * 3);
  for (int i = 0; i < w * h; ++i) {
    const cv::Vec2d p = xy.at<cv::Vec2d>(0, i);
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + 1.0);
    rays[3 * i] = static_cast<float>(p[0] / n);
    rays[3 * i + 1] = static_cast<float>(p[1] / n);
    rays[3 * i + 2] = static_cast<float>(1.0 / n);
  }
  return rays;
}

}  // namespace

struct StereoRenderer::View {
  PinholeCamera camera;
  int w = 0, h = 0, hw = 0, hh = 0;
  std::vector<float> ray_full;  // unit ray per pixel, camera frame (x, y, z)
  // Unit ray per half-resolution pixel, per row in planes of hw_lanes (hw rounded up to
  // whole lanes of poolRowGeometry): x, then y, then z.
  int hw_lanes = 0;
  std::vector<float> ray_half_planar;
  // Per-frame buffers. The scattered sources are accumulated straight at the blurs'
  // resolutions: narrow at 1/2 of half resolution, wide at 1/4 (box means, as INTER_AREA).
  cv::Mat u_half, n_reduced, w_reduced, n_up, w_up, composed_half;
  cv::Mat n_bg, w_bg;               // the background's sources (half res) under the objects
  std::vector<float> n_row, w_row;  // one half-resolution row of them
  std::vector<float> zbuf;
  // Per full-resolution row, the columns [first, last] that may hold hits (first > last:
  // none).
  std::vector<int> row_hit_first, row_hit_last;
  // The 2x upsampling's bilinear taps per full-resolution column and row (x0, x1, fx).
  struct Tap {
    int i0, i1;
    float f;
  };
  std::vector<Tap> tap_x, tap_y;
  // The pixels an object hit this frame: index y * w + x, and x, y (kept so that the
  // per-hit loops need no division).
  struct Hit {
    int idx, x, y;
  };
  std::vector<Hit> hits;
  std::vector<Bgr> hit_j;
  std::vector<Bgr> hit_u;  // per hit: its direct signal and backscatter
  PoolRowBuffers pool_row;
};

// Light and water for one frame, tabulated over range and depth.
struct StereoRenderer::FrameLight {
  float range_step = 1, inv_range_step = 1;
  // Per range bin: T0[3], Tn[3], Tw[3], B[3] (ambient veil), G[3] (lamp backscatter
  // per cd of lamp intensity).
  std::vector<float> range_table;
  float depth_step = 1, inv_depth_step = 1;
  std::vector<float> depth_table;  // E_d per depth bin, 3 channels (lx)
  Bgr e_up;                        // upwelling irradiance (lx)
  Bgr e_surface;                   // just below the surface (lx)
  float surface_z = 0;
  // Lamp.
  bool lamp = false;
  float lamp_intensity_cd = 0, lamp_cos_inner = 1, lamp_cos_outer = 1;

  // By table bin (poolRowGeometry computes the bins of a whole row at once) ...
  inline const float* rangeRow(int bin) const {
    return &range_table[static_cast<size_t>(bin) * 15];
  }
  inline Bgr downwellingAt(int bin) const {
    const float* e = &depth_table[static_cast<size_t>(bin) * 3];
    return Bgr(e[0], e[1], e[2]);
  }
  // Ambient irradiance on a surface with world normal z-component nz at depth bin `bin`.
  inline Bgr ambientAt(float nz, int bin) const {
    const Bgr ed = downwellingAt(bin);
    const float up = 0.5f * (1 + nz), dn = 0.5f * (1 - nz);
    return Bgr(ed[0] * up + e_up[0] * dn, ed[1] * up + e_up[1] * dn, ed[2] * up + e_up[2] * dn);
  }
  // ... and by range or depth (mm).
  inline const float* atRange(float z) const {
    const float f = std::min(z * inv_range_step, static_cast<float>(kRangeTableSize - 1));
    return rangeRow(static_cast<int>(f + 0.5f));
  }
  inline int depthBin(float depth) const {
    const float f =
        std::clamp(depth * inv_depth_step, 0.0f, static_cast<float>(kDepthTableSize - 1));
    return static_cast<int>(f + 0.5f);
  }
  inline Bgr downwelling(float depth) const { return downwellingAt(depthBin(depth)); }
  inline Bgr ambient(float nz, float depth) const { return ambientAt(nz, depthBin(depth)); }
  inline float lampProfile(float cos_theta) const {
    if (cos_theta >= lamp_cos_inner) return lamp_intensity_cd;
    if (cos_theta <= lamp_cos_outer) return 0.0f;
    return lamp_intensity_cd * (cos_theta - lamp_cos_outer) / (lamp_cos_inner - lamp_cos_outer);
  }
};

// Objects of a frame in one camera's frame.
struct StereoRenderer::Objects {
  struct Sphere {
    Eigen::Vector3f c;
    float r;
    Bgr emitted, albedo;
  };
  struct Box {
    Eigen::Matrix3f R_cam_box;  // box axes in the camera frame
    Eigen::Vector3f center;
    Eigen::Vector3f half;
    Bgr albedo;
    // A printed tag on the -z face: bitmap cells (0 black, else white) over a square
    // of tag_width_mm centred on the face.
    const cv::Mat* tag = nullptr;
    float tag_width_mm = 0;
    Bgr tag_black, tag_white;
  };
  std::vector<Sphere> spheres;
  std::vector<Box> boxes;
  float reference_range_mm = 1000;  // the marker's distance: sets the blur widths
};

StereoRenderer::StereoRenderer(const Scene& scene) : scene_(scene) {
  setWater(scene.water);
  if (scene_.marker_tag)
    tag_bitmap_ = aprilTagBitmap(scene_.marker_tag->family, scene_.marker_tag->id);
  const PinholeCamera* cams[2] = {&scene_.rig.left, &scene_.rig.right};
  for (int v = 0; v < 2; ++v) {
    auto view = std::make_unique<View>();
    view->camera = *cams[v];
    view->w = cams[v]->width();
    view->h = cams[v]->height();
    view->hw = view->w / 2;
    view->hh = view->h / 2;
    // A half-resolution pixel covers full-resolution pixels 2x..2x+1: its centre is 2x+0.5.
    view->ray_full = rayTable(*cams[v], view->w, view->h, 1.0, 0.0);
    const std::vector<float> ray_half = rayTable(*cams[v], view->hw, view->hh, 2.0, 0.5);
    // Padded to whole lanes with copies of the row's last ray.
    const int n = view->hw_lanes = (view->hw + kLanes - 1) / kLanes * kLanes;
    view->ray_half_planar.resize(static_cast<size_t>(n) * view->hh * 3);
    for (int y = 0; y < view->hh; ++y)
      for (int x = 0; x < n; ++x)
        for (int c = 0; c < 3; ++c)
          view->ray_half_planar[(static_cast<size_t>(y) * 3 + c) * n + x] =
              ray_half[(static_cast<size_t>(y) * view->hw + std::min(x, view->hw - 1)) * 3 + c];
    view->zbuf.assign(static_cast<size_t>(view->w) * view->h, kInf);
    view->row_hit_first.assign(view->h, view->w);
    view->row_hit_last.assign(view->h, -1);
    // The mapping of the 2x upsampling in composeAndExpose (full x = 2 * half x + 0.5).
    const auto taps = [](int n_full, int n_half) {
      std::vector<View::Tap> t(n_full);
      for (int x = 0; x < n_full; ++x) {
        const float sx = std::clamp((x + 0.5f) * 0.5f - 0.5f, 0.0f, n_half - 1.0f);
        const int x0 = static_cast<int>(sx);
        t[x] = {x0, std::min(x0 + 1, n_half - 1), sx - x0};
      }
      return t;
    };
    view->tap_x = taps(view->w, view->hw);
    view->tap_y = taps(view->h, view->hh);
    view->hit_j.resize(static_cast<size_t>(view->w) * view->h);
    views_.push_back(std::move(view));
  }
}

StereoRenderer::~StereoRenderer() = default;

StereoRenderer::StageStart StereoRenderer::stageStart() { return {Clock::now(), threadCpuMs()}; }

void StereoRenderer::addStage(double RenderTimings::*stage, const StageStart& start) {
  timings_.*stage += std::chrono::duration<double, std::milli>(Clock::now() - start.wall).count();
  cpu_timings_.*stage += threadCpuMs() - start.cpu_ms;
}

void StereoRenderer::setWater(const Water& water) {
  scene_.water = water;
  optics_ = waterOpticsForTurbidity(water.turbidity_ftu);
}
void StereoRenderer::setLight(const Light& light) { scene_.light = light; }
void StereoRenderer::setCameraSettings(const CameraSettings& camera) { scene_.camera = camera; }

RenderedPair StereoRenderer::render(const Eigen::Isometry3d& T_world_left,
                                    const Eigen::Isometry3d& T_left_marker, uint64_t frame_index) {
  return render(FramePoses{T_world_left, T_world_left * T_left_marker}, frame_index);
}

bool StereoRenderer::WaterRangeTable::matches(const WaterOptics& w, double z_max,
                                              bool backscatter) const {
  return !values.empty() && z_max_mm == z_max && with_backscatter == backscatter &&
         (optics.absorption_per_mm == w.absorption_per_mm).all() &&
         (optics.scattering_per_mm == w.scattering_per_mm).all() &&
         optics.narrow_fraction == w.narrow_fraction && optics.wide_fraction == w.wide_fraction &&
         optics.narrow_sigma_rad == w.narrow_sigma_rad &&
         optics.wide_sigma_rad == w.wide_sigma_rad &&
         optics.backscatter_vsf_per_sr == w.backscatter_vsf_per_sr &&
         optics.ambient_veil_factor == w.ambient_veil_factor;
}

const StereoRenderer::WaterRangeTable& StereoRenderer::waterRangeTable(double z_max) {
  WaterRangeTable& table = water_table_;
  const WaterOptics& w = optics_;
  if (table.matches(w, z_max, switches_.backscatter)) return table;
  table.optics = w;
  table.z_max_mm = z_max;
  table.with_backscatter = switches_.backscatter;
  table.values.assign(kRangeTableSize * 15, 0.0f);
  table.attenuated.resize(kRangeTableSize);
  const float range_step = static_cast<float>(z_max / (kRangeTableSize - 1));  // as FrameLight's
  const Eigen::Array3d c_att = w.attenuation();
  // Lamp backscatter per cd: beta(pi) * int_{s0}^{z} exp(-2 c s) / s^2 ds (s in m),
  // accumulated with the trapezoid rule along the table.
  Eigen::Array3d g_acc = Eigen::Array3d::Zero();
  Eigen::Array3d g_prev = Eigen::Array3d::Zero();
  const Eigen::Array3d beta_pi = w.scattering_per_mm * 1e3 * w.backscatter_vsf_per_sr;  // 1/(m sr)
  for (int i = 0; i < kRangeTableSize; ++i) {
    const double z = i * range_step;
    const PathTransmission t = pathTransmission(w, z);
    Eigen::Array3d g_here = Eigen::Array3d::Zero();
    if (z >= kLampOverlapStartMm) {
      const double s_m = z * 1e-3;
      g_here = (-2.0 * c_att * z).exp() / (s_m * s_m);
      g_acc += 0.5 * (g_here + g_prev) * (range_step * 1e-3);
    }
    g_prev = g_here;
    table.attenuated[i] = (-c_att * z).exp();
    const Eigen::Array3d lamp_bs =
        switches_.backscatter ? Eigen::Array3d(beta_pi * g_acc) : Eigen::Array3d::Zero();
    const Bgr vals[5] = {Bgr::fromRgb(t.unscattered), Bgr::fromRgb(t.narrow), Bgr::fromRgb(t.wide),
                         Bgr(), Bgr::fromRgb(lamp_bs)};
    for (int k = 0; k < 5; ++k)
      for (int c = 0; c < 3; ++c) table.values[i * 15 + k * 3 + c] = vals[k][c];
  }
  return table;
}

RenderedPair StereoRenderer::render(const FramePoses& poses, uint64_t frame_index) {
  timings_ = {};
  cpu_timings_ = {};
  StageStart t0 = stageStart();
  const WaterOptics& w = optics_;
  const Pool& pool = scene_.pool;
  FrameLight light;
  light.surface_z = static_cast<float>(pool.size_mm.z());
  const Eigen::Array3d kd = w.diffuseAttenuation();
  const double e0 = scene_.light.ambient_lux;
  light.depth_step = static_cast<float>(pool.size_mm.z() / (kDepthTableSize - 1));
  light.inv_depth_step = 1.0f / light.depth_step;
  light.depth_table.resize(kDepthTableSize * 3);
  for (int i = 0; i < kDepthTableSize; ++i) {
    const Bgr e = Bgr::fromRgb(Eigen::Array3d(e0 * (-kd * (i * light.depth_step)).exp()));
    for (int c = 0; c < 3; ++c) light.depth_table[i * 3 + c] = e[c];
  }
  light.e_surface = Bgr::fromRgb(Eigen::Array3d(Eigen::Array3d::Constant(e0)));
  // Upwelling light: the floor's reflection of the light reaching it.
  const Eigen::Array3d e_floor = e0 * (-kd * pool.size_mm.z()).exp();
  light.e_up = Bgr::fromRgb(Eigen::Array3d(e_floor * pool.floor.albedo_rgb.array()));

  const double cam_depth = pool.size_mm.z() - poses.T_world_left.translation().z();
  const Eigen::Array3d e_cam = e0 * (-kd * std::clamp(cam_depth, 0.0, pool.size_mm.z())).exp();
  const Eigen::Array3d e_up_rgb = e_floor * pool.floor.albedo_rgb.array();
  const Eigen::Array3d veil_inf =
      switches_.backscatter ? Eigen::Array3d(w.singleScatterAlbedo() * w.ambient_veil_factor *
                                             (e_cam + e_up_rgb) / (2 * std::numbers::pi))
                            : Eigen::Array3d::Zero();

  const VehicleLamp& lamp = scene_.light.lamp;
  light.lamp = lamp.flux_lm > 0;
  if (light.lamp) {
    const double th = lamp.beam_half_angle_deg * std::numbers::pi / 180.0;
    const double th_outer = th + 5.0 * std::numbers::pi / 180.0;
    light.lamp_cos_inner = static_cast<float>(std::cos(th));
    light.lamp_cos_outer = static_cast<float>(std::cos(th_outer));
    light.lamp_intensity_cd =
        static_cast<float>(lamp.flux_lm / (2 * std::numbers::pi * (1 - std::cos(th))));
  }

  const double z_max = pool.size_mm.norm() + 2000.0;
  light.range_step = static_cast<float>(z_max / (kRangeTableSize - 1));
  light.inv_range_step = 1.0f / light.range_step;
  const WaterRangeTable& water = waterRangeTable(z_max);
  light.range_table.resize(kRangeTableSize * 15);
  for (int i = 0; i < kRangeTableSize; ++i) {
    const Eigen::Array3d veil = veil_inf * (1.0 - water.attenuated[i]);
    const Bgr v = Bgr::fromRgb(veil);
    float* row = &light.range_table[i * 15];
    std::copy(water.values.begin() + i * 15, water.values.begin() + i * 15 + 9, row);
    for (int c = 0; c < 3; ++c) row[9 + c] = v[c];
    std::copy(water.values.begin() + i * 15 + 12, water.values.begin() + i * 15 + 15, row + 12);
  }

  // Objects in the left camera frame; the right view maps them through T_right_left.
  Objects objects_left;
  const Eigen::Isometry3d T_left_world = poses.T_world_left.inverse();
  const Eigen::Isometry3d T_left_marker = T_left_world * poses.T_world_marker;
  for (const auto& s : scene_.marker.spheres) {
    const std::string& color = scene_.marker.colors[s.color].name;
    double current = 0.0;
    for (const auto& [name, ma] : scene_.light.led_current_ma)
      if (name == color) current = ma;
    const SphereAppearance a = sphereAppearance(color, s.radius_mm, current);
    objects_left.spheres.push_back({(T_left_marker * s.center_mm).cast<float>(),
                                    static_cast<float>(s.radius_mm), Bgr::fromRgb(a.emitted_rgb),
                                    Bgr::fromRgb(a.albedo_rgb)});
  }
  if (scene_.marker.box) {
    const MarkerBox& b = *scene_.marker.box;
    objects_left.boxes.push_back(
        {T_left_marker.linear().cast<float>(), (T_left_marker * b.center_mm).cast<float>(),
         (0.5 * b.size_mm).cast<float>(), Bgr::fromRgb(scene_.marker_box_albedo_rgb), nullptr, 0.0f,
         Bgr(), Bgr()});
    if (scene_.marker_tag && !tag_bitmap_.empty()) {
      auto& box = objects_left.boxes.back();
      box.tag = &tag_bitmap_;
      box.tag_width_mm = static_cast<float>(scene_.marker_tag->size_mm * tag_bitmap_.cols /
                                            (tag_bitmap_.cols - 2.0));
      box.tag_black = Bgr(1, 1, 1) * static_cast<float>(scene_.marker_tag->black_albedo);
      box.tag_white = Bgr(1, 1, 1) * static_cast<float>(scene_.marker_tag->white_albedo);
    }
  }
  for (const auto& o : scene_.clutter) {
    const Eigen::Vector3f c = (T_left_world * o.center_world_mm).cast<float>();
    if (o.shape == ClutterObject::Shape::kSphere)
      objects_left.spheres.push_back(
          {c, static_cast<float>(o.radius_mm), Bgr(), Bgr::fromRgb(o.albedo_rgb)});
    else
      objects_left.boxes.push_back({T_left_world.linear().cast<float>(), c,
                                    (0.5 * o.size_mm).cast<float>(), Bgr::fromRgb(o.albedo_rgb),
                                    nullptr, 0.0f, Bgr(), Bgr()});
  }
  objects_left.reference_range_mm = static_cast<float>(T_left_marker.translation().norm());
  Objects objects_right = objects_left;
  objects_right.reference_range_mm =
      static_cast<float>((scene_.rig.T_right_left * T_left_marker).translation().norm());
  const Eigen::Isometry3f T_rl = scene_.rig.T_right_left.cast<float>();
  for (auto& s : objects_right.spheres) s.c = T_rl * s.c;
  for (auto& b : objects_right.boxes) {
    b.center = T_rl * b.center;
    b.R_cam_box = T_rl.linear() * b.R_cam_box;
  }
  addStage(&RenderTimings::setup_ms, t0);

  RenderedPair out;
  renderView(0, poses.T_world_left, objects_left, light);
  renderView(1, poses.T_world_left * scene_.rig.T_right_left.inverse(), objects_right, light);

  t0 = stageStart();
  Exposure e{scene_.camera.exposure_ms, scene_.camera.gain};
  if (scene_.camera.auto_exposure) {
    // Meter the left image's green channel (its half-resolution composite, a 1/2
    // subsample of it is plenty).
    const cv::Mat& m = views_[0]->composed_half;
    double sum = 0;
    int n = 0;
    for (int y = 0; y < m.rows; y += 2) {
      const float* p = m.ptr<float>(y);
      for (int x = 0; x < m.cols; x += 2, ++n) sum += p[3 * x + 1];
    }
    e = autoExposure(sensor_.model(), sum / std::max(n, 1));
  }
  out.exposure = e;
  const uint64_t seed = scene_.camera.seed * 0x9E3779B97F4A7C15ull + frame_index * 2;
  const bool keep = switches_.keep_radiance;
  composeAndExpose(0, e, seed, &out.left, keep ? &out.left_radiance : nullptr);
  composeAndExpose(1, e, seed + 1, &out.right, keep ? &out.right_radiance : nullptr);
  addStage(&RenderTimings::sensor_ms, t0);
  return out;
}

void StereoRenderer::renderView(int vi, const Eigen::Isometry3d& T_world_cam,
                                const Objects& objects, const FrameLight& L) {
  View& v = *views_[vi];
  const Pool& pool = scene_.pool;
  StageStart t0 = stageStart();
  v.u_half.create(v.hh, v.hw, CV_32FC3);
  const int qw = std::max(v.hw / kNarrowReduction, 1), qh = std::max(v.hh / kNarrowReduction, 1);
  const int ew = std::max(v.hw / kWideReduction, 1), eh = std::max(v.hh / kWideReduction, 1);
  v.n_reduced.create(qh, qw, CV_32FC3);
  v.w_reduced.create(eh, ew, CV_32FC3);
  v.n_reduced.setTo(0);
  v.w_reduced.setTo(0);
  v.n_row.resize(3 * v.hw);
  v.w_row.resize(3 * v.hw);
  const Eigen::Matrix3f R = T_world_cam.linear().cast<float>();
  const Eigen::Vector3f o = T_world_cam.translation().cast<float>();
  const Eigen::Vector3f lo(-0.5f * pool.size_mm.x(), -0.5f * pool.size_mm.y(), 0.0f);
  const Eigen::Vector3f hi(0.5f * pool.size_mm.x(), 0.5f * pool.size_mm.y(), pool.size_mm.z());
  const float inv_pi = static_cast<float>(1.0 / std::numbers::pi);
  const float floor_mean = static_cast<float>(pool.floor.albedo_rgb.mean());
  // Lamp in this camera's frame: at the left camera, along its axis.
  Eigen::Vector3f lamp_pos = Eigen::Vector3f::Zero(), lamp_axis = Eigen::Vector3f::UnitZ();
  if (vi == 1) {
    const Eigen::Isometry3f T_rl = scene_.rig.T_right_left.cast<float>();
    lamp_pos = T_rl.translation();
    lamp_axis = T_rl.linear().col(2);
  }
  // Irradiance from the lamp on a point p (camera frame) with normal n, in lx.
  const auto lampIrradiance = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& n, Bgr* e) {
    const Eigen::Vector3f d = p - lamp_pos;
    const float dist = d.norm();
    const float cos_beam = d.dot(lamp_axis) / dist;
    const float cos_inc = -n.dot(d) / dist;
    if (cos_inc <= 0) return;
    const float i = L.lampProfile(cos_beam);
    if (i <= 0) return;
    const float* tr = L.atRange(dist);
    const float k = i * cos_inc / (dist * dist * 1e-6f);
    for (int c = 0; c < 3; ++c) (*e)[c] += k * tr[c];
  };

  // The objects' projected bounding rectangles (full resolution).
  const PinholeCamera& cam = v.camera;
  const cv::Rect image_rect(0, 0, v.w, v.h);
  const auto rectOf = [&](const std::vector<Eigen::Vector3f>& pts) {
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& p : pts) {
      if (p.z() < 1.0f) return image_rect;
      const Eigen::Vector2d uv = cam.project(p.cast<double>());
      x0 = std::min(x0, uv.x()), y0 = std::min(y0, uv.y());
      x1 = std::max(x1, uv.x()), y1 = std::max(y1, uv.y());
    }
    const int m = 3;
    x0 = std::clamp(x0, -1.0 * m, v.w + 1.0 * m), x1 = std::clamp(x1, -1.0 * m, v.w + 1.0 * m);
    y0 = std::clamp(y0, -1.0 * m, v.h + 1.0 * m), y1 = std::clamp(y1, -1.0 * m, v.h + 1.0 * m);
    const cv::Rect r(static_cast<int>(std::floor(x0)) - m, static_cast<int>(std::floor(y0)) - m,
                     static_cast<int>(std::ceil(x1 - x0)) + 2 * m + 1,
                     static_cast<int>(std::ceil(y1 - y0)) + 2 * m + 1);
    return r & image_rect;
  };
  cv::Rect hit_rect;
  std::vector<cv::Rect> sphere_rects, box_rects;
  for (const auto& s : objects.spheres) {
    const float dist = s.c.norm();
    if (dist <= s.r) {
      sphere_rects.emplace_back();
      continue;
    }
    // Silhouette: the circle where the tangent cone touches the sphere.
    const Eigen::Vector3f axis = s.c / dist;
    const Eigen::Vector3f e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    const float k = 1.0f - s.r * s.r / (dist * dist);
    const float rad = s.r * std::sqrt(k);
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 24; ++i) {
      const float a = static_cast<float>(2 * std::numbers::pi * i / 24);
      pts.push_back(s.c * k + rad * 1.02f * (std::cos(a) * e1 + std::sin(a) * e2));
    }
    sphere_rects.push_back(rectOf(pts));
    hit_rect |= sphere_rects.back();
  }
  for (const auto& b : objects.boxes) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3f corner((i & 1 ? 1 : -1) * b.half.x(), (i & 2 ? 1 : -1) * b.half.y(),
                                   (i & 4 ? 1 : -1) * b.half.z());
      pts.push_back(b.center + b.R_cam_box * corner);
    }
    box_rects.push_back(rectOf(pts));
    hit_rect |= box_rects.back();
  }
  // Where hits may replace the background's scattered sources: the union of the
  // objects' rectangles at half resolution; the background keeps its sources there.
  const cv::Rect half_rect =
      cv::Rect(hit_rect.x / 2, hit_rect.y / 2, hit_rect.width / 2 + 2, hit_rect.height / 2 + 2) &
      cv::Rect(0, 0, v.hw, v.hh);
  v.n_bg.create(std::max(half_rect.height, 1), std::max(half_rect.width, 1), CV_32FC3);
  v.w_bg.create(v.n_bg.size(), CV_32FC3);

  // Background: the pool, analytically, at half resolution: per row, the geometry of
  // every pixel (vectorised), then its light from the frame's tables.
  PoolGeometry g;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.R[3 * r + c] = R(r, c);
  for (int a = 0; a < 3; ++a) {
    g.o[a] = o[a], g.lo[a] = lo[a], g.hi[a] = hi[a];
    g.hi_minus_o[a] = hi[a] - o[a], g.lo_minus_o[a] = lo[a] - o[a];
  }
  g.snell_cos = static_cast<float>(kSnellWindowCos);
  if (static_cast<double>(g.snell_cos) > kSnellWindowCos)
    g.snell_cos = std::nextafter(g.snell_cos, 0.0f);
  g.surface_z = L.surface_z;
  g.inv_depth_step = L.inv_depth_step;
  g.inv_range_step = L.inv_range_step;
  const SurfaceFinish* finishes[2] = {&pool.floor, &pool.walls};
  for (int k = 0; k < 2; ++k) {
    const SurfaceFinish& f = *finishes[k];
    g.tiled[k] = f.tile_mm > 0;
    g.inv_tile[k] = g.tiled[k] ? 1.0f / static_cast<float>(f.tile_mm) : 0.0f;
    g.grout[k] = g.tiled[k] ? static_cast<float>(f.grout_mm) / static_cast<float>(f.tile_mm) : 0.0f;
    const Bgr a = Bgr::fromRgb(f.albedo_rgb), ga = Bgr::fromRgb(f.grout_rgb);
    for (int c = 0; c < 3; ++c) g.albedo[k][c] = a[c], g.grout_albedo[k][c] = ga[c];
  }
  // The water surface from below: the sky through Snell's window, else the pool.
  Bgr j_surface[2];
  {
    const Bgr sky = L.downwelling(0), pool_floor = L.downwelling(pool.size_mm.z());
    for (int c = 0; c < 3; ++c) {
      j_surface[kSkyWindow][c] = static_cast<float>(kSkyTransmission) * sky[c] * inv_pi;
      j_surface[kMirroredPool][c] = floor_mean * pool_floor[c] * inv_pi;
    }
  }
  PoolLightTables lt;
  lt.depth_table = L.depth_table.data();
  lt.range_table = L.range_table.data();
  for (int c = 0; c < 3; ++c) {
    lt.e_up[c] = L.e_up[c];
    for (int k = 0; k < 2; ++k) lt.j_surface[k][c] = j_surface[k][c];
  }
  lt.inv_pi = inv_pi;
  PoolRowBuffers& pr = v.pool_row;
  pr.resize(v.hw_lanes);
  const float k_narrow = 1.0f / (kNarrowReduction * kNarrowReduction);
  const float k_wide = 1.0f / (kWideReduction * kWideReduction);
  for (int y = 0; y < v.hh; ++y) {
    float* u_row = v.u_half.ptr<float>(y);
    float* n_row = v.n_row.data();
    float* w_row = v.w_row.data();
    const int n = v.hw_lanes;
    const float* rays = &v.ray_half_planar[static_cast<size_t>(y) * n * 3];
    poolRowGeometry(g, rays, rays + n, rays + 2 * n, n, pr.t.data(), pr.surface.data(),
                    pr.albedo[0].data(), pr.albedo[1].data(), pr.albedo[2].data(),
                    pr.depth_bin.data(), pr.range_bin.data());
    if (!L.lamp) {
      poolRowLight(lt, pr.surface.data(), pr.albedo[0].data(), pr.albedo[1].data(),
                   pr.albedo[2].data(), pr.depth_bin.data(), pr.range_bin.data(), n, v.hw, u_row,
                   n_row, w_row);
    } else {
      // With the lamp: its irradiance on the pool and its backscatter, per pixel.
      for (int x = 0; x < v.hw; ++x) {
        const int32_t surface = pr.surface[x];
        const float t = pr.t[x];
        const Eigen::Vector3f dc(rays[x], rays[n + x], rays[2 * n + x]);
        Bgr j;
        if (surface < kPoolFloor) {
          j = j_surface[surface];
        } else {
          // Ambient irradiance (floor normal up, walls level), plus the lamp's.
          Bgr e = L.ambientAt(surface == kPoolFloor ? 1.0f : 0.0f, pr.depth_bin[x]);
          const Eigen::Vector3f d = R * dc;
          Eigen::Vector3f n = Eigen::Vector3f::Zero();
          const int axis = surface == kPoolFloor ? 2 : surface == kWallX ? 0 : 1;
          n[axis] = axis == 2 ? 1.0f : (d[axis] > 0 ? -1.0f : 1.0f);
          lampIrradiance(t * dc, R.transpose() * n, &e);
          for (int c = 0; c < 3; ++c) j[c] = pr.albedo[c][x] * e[c] * inv_pi;
        }
        const float* tr = L.rangeRow(pr.range_bin[x]);
        const float lamp_i = L.lampProfile(dc.dot(lamp_axis));
        for (int c = 0; c < 3; ++c) {
          u_row[3 * x + c] = j[c] * tr[c] + tr[9 + c] + lamp_i * tr[12 + c];
          n_row[3 * x + c] = j[c] * tr[3 + c];
          w_row[3 * x + c] = j[c] * tr[6 + c];
        }
      }
    }
    // The row's share of the reduced sources (box means; a last partial block, if the
    // size does not divide, goes to the last reduced pixel).
    accumulateReducedRow(n_row, v.hw, kNarrowReduction, k_narrow,
                         v.n_reduced.ptr<float>(std::min(y / kNarrowReduction, qh - 1)), qw);
    accumulateReducedRow(w_row, v.hw, kWideReduction, k_wide,
                         v.w_reduced.ptr<float>(std::min(y / kWideReduction, eh - 1)), ew);
    if (y >= half_rect.y && y < half_rect.y + half_rect.height) {
      const int r = y - half_rect.y, n = 3 * half_rect.width, x0 = 3 * half_rect.x;
      std::copy(n_row + x0, n_row + x0 + n, v.n_bg.ptr<float>(r));
      std::copy(w_row + x0, w_row + x0 + n, v.w_bg.ptr<float>(r));
    }
  }
  addStage(&RenderTimings::background_ms, t0);

  // Objects: ray-cast at full resolution inside their projected bounding rectangles.
  t0 = stageStart();
  v.hits.clear();
  const Eigen::Vector3f world_up_cam = R.transpose() * Eigen::Vector3f::UnitZ();
  const float cam_z = o.z();
  // Shade a hit at p (camera frame) with normal n: emission + albedo * irradiance / pi.
  const auto shade = [&](int idx, int x, int y, float t, const Eigen::Vector3f& p,
                         const Eigen::Vector3f& n, const Bgr& albedo, const Bgr& emitted) {
    if (!(t < v.zbuf[idx])) return;
    if (v.zbuf[idx] == kInf) v.hits.push_back({idx, x, y});
    v.zbuf[idx] = t;
    const float depth = L.surface_z - (cam_z + world_up_cam.dot(p));
    Bgr e = L.ambient(world_up_cam.dot(n), depth);
    if (L.lamp) lampIrradiance(p, n, &e);
    Bgr& j = v.hit_j[idx];
    for (int c = 0; c < 3; ++c) j[c] = emitted[c] + albedo[c] * e[c] * inv_pi;
  };
  for (size_t si = 0; si < objects.spheres.size(); ++si) {
    const auto& s = objects.spheres[si];
    const cv::Rect& r = sphere_rects[si];
    const float cc = s.c.squaredNorm() - s.r * s.r;
    const float inv_r = 1.0f / s.r;
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        const int idx = y * v.w + x;
        const float* ray = &v.ray_full[static_cast<size_t>(idx) * 3];
        const Eigen::Vector3f d(ray[0], ray[1], ray[2]);
        const float b = d.dot(s.c);
        const float disc = b * b - cc;
        if (disc < 0) continue;
        const float t = b - std::sqrt(disc);
        if (t <= 0) continue;
        const Eigen::Vector3f p = t * d;
        shade(idx, x, y, t, p, (p - s.c) * inv_r, s.albedo, s.emitted);
      }
  }
  for (size_t bi = 0; bi < objects.boxes.size(); ++bi) {
    const auto& b = objects.boxes[bi];
    const cv::Rect& r = box_rects[bi];
    const Eigen::Matrix3f Rt = b.R_cam_box.transpose();
    const Eigen::Vector3f ob = -(Rt * b.center);  // camera origin in the box frame
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        const int idx = y * v.w + x;
        const float* ray = &v.ray_full[static_cast<size_t>(idx) * 3];
        const Eigen::Vector3f d(ray[0], ray[1], ray[2]);
        const Eigen::Vector3f db = Rt * d;
        float t_near = -kInf, t_far = kInf;
        int face = 0;
        for (int a = 0; a < 3; ++a) {
          const float inv = 1.0f / db[a];
          float ta = (-b.half[a] - ob[a]) * inv, tb = (b.half[a] - ob[a]) * inv;
          if (ta > tb) std::swap(ta, tb);
          if (ta > t_near) {
            t_near = ta;
            face = a;
          }
          t_far = std::min(t_far, tb);
        }
        if (t_near > t_far || t_near <= 0) continue;
        Eigen::Vector3f nb = Eigen::Vector3f::Zero();
        nb[face] = db[face] > 0 ? -1.0f : 1.0f;
        Bgr albedo = b.albedo;
        if (b.tag && face == 2 && db[2] > 0) {
          // On the -z face: the tag's cell under the hit.
          const Eigen::Vector3f pb = ob + t_near * db;
          const float cell = b.tag_width_mm / static_cast<float>(b.tag->cols);
          const float u = (pb.x() + 0.5f * b.tag_width_mm) / cell;
          const float w = (pb.y() + 0.5f * b.tag_width_mm) / cell;
          if (u >= 0 && w >= 0 && u < b.tag->cols && w < b.tag->rows)
            albedo = b.tag->at<uint8_t>(static_cast<int>(w), static_cast<int>(u)) ? b.tag_white
                                                                                  : b.tag_black;
        }
        shade(idx, x, y, t_near, t_near * d, b.R_cam_box * nb, albedo, Bgr());
      }
  }
  // Hits: their direct signal and backscatter at full resolution; their scattered
  // parts replace the background's share of the reduced sources (a full-resolution
  // pixel is 1/4 of a half-resolution one, which is 1/4 or 1/16 of a reduced one).
  const float k_hit_narrow = 0.25f * k_narrow, k_hit_wide = 0.25f * k_wide;
  std::vector<Bgr>& hit_u = v.hit_u;  // every element is written below
  hit_u.resize(v.hits.size());
  for (size_t i = 0; i < v.hits.size(); ++i) {
    const int idx = v.hits[i].idx, x = v.hits[i].x, y = v.hits[i].y;
    const float t = v.zbuf[idx];
    const float* tr = L.atRange(t);
    const float* ray = &v.ray_full[static_cast<size_t>(idx) * 3];
    const float lamp_i =
        L.lamp ? L.lampProfile(Eigen::Vector3f(ray[0], ray[1], ray[2]).dot(lamp_axis)) : 0.0f;
    const Bgr& j = v.hit_j[idx];
    const int hx = std::min(x / 2, v.hw - 1), hy = std::min(y / 2, v.hh - 1);
    float* nq = v.n_reduced.ptr<float>(std::min(hy / kNarrowReduction, qh - 1)) +
                3 * std::min(hx / kNarrowReduction, qw - 1);
    float* we = v.w_reduced.ptr<float>(std::min(hy / kWideReduction, eh - 1)) +
                3 * std::min(hx / kWideReduction, ew - 1);
    const float* nb = v.n_bg.ptr<float>(hy - half_rect.y) + 3 * (hx - half_rect.x);
    const float* wb = v.w_bg.ptr<float>(hy - half_rect.y) + 3 * (hx - half_rect.x);
    for (int c = 0; c < 3; ++c) {
      hit_u[i][c] = j[c] * tr[c] + tr[9 + c] + lamp_i * tr[12 + c];
      nq[c] += k_hit_narrow * (j[c] * tr[3 + c] - nb[c]);
      we[c] += k_hit_wide * (j[c] * tr[6 + c] - wb[c]);
    }
  }
  addStage(&RenderTimings::objects_ms, t0);

  t0 = stageStart();
  const double f_half = 0.25 * (cam.fx() + cam.fy());
  if (switches_.forward_scatter) {
    const double b_mm = optics_.scattering_per_mm[1];
    const double n_narrow = optics_.narrow_fraction * b_mm * objects.reference_range_mm;
    const double n_wide = optics_.wide_fraction * b_mm * objects.reference_range_mm;
    forwardScatterReduced(v.n_reduced, v.w_reduced, kNarrowReduction, kWideReduction,
                          optics_.narrow_sigma_rad * std::sqrt(1.0 + n_narrow / 3.0) * f_half,
                          optics_.wide_sigma_rad * std::sqrt(1.0 + n_wide / 3.0) * f_half,
                          v.u_half.size(), &v.n_up, &v.w_up);
  } else {
    // Without forward scatter its light is dropped (the image is J T0 + B).
    v.n_up.create(v.hh, v.hw, CV_32FC3);
    v.n_up.setTo(0);
    v.w_up.create(v.hh, v.hw, CV_32FC3);
    v.w_up.setTo(0);
  }
  addStage(&RenderTimings::scatter_ms, t0);

  t0 = stageStart();
  v.composed_half.create(v.hh, v.hw, CV_32FC3);
  for (int y = 0; y < v.hh; ++y) {
    const float* u = v.u_half.ptr<float>(y);
    const float* n = v.n_up.ptr<float>(y);
    const float* w = v.w_up.ptr<float>(y);
    float* out = v.composed_half.ptr<float>(y);
    for (int i = 0; i < 3 * v.hw; ++i) out[i] = u[i] + n[i] + w[i];
  }
  // Hits keep their full-resolution direct signal plus the scattered light sampled
  // bilinearly (the mapping of the 2x upsampling in composeAndExpose).
  std::fill(v.row_hit_first.begin(), v.row_hit_first.end(), v.w);
  std::fill(v.row_hit_last.begin(), v.row_hit_last.end(), -1);
  for (size_t i = 0; i < v.hits.size(); ++i) {
    const int idx = v.hits[i].idx, x = v.hits[i].x, y = v.hits[i].y;
    const int x0 = v.tap_x[x].i0, x1 = v.tap_x[x].i1, y0 = v.tap_y[y].i0, y1 = v.tap_y[y].i1;
    const float fx = v.tap_x[x].f, fy = v.tap_y[y].f;
    const float* na = v.n_up.ptr<float>(y0);
    const float* nb = v.n_up.ptr<float>(y1);
    const float* wa = v.w_up.ptr<float>(y0);
    const float* wb = v.w_up.ptr<float>(y1);
    Bgr& dst = v.hit_j[idx];
    for (int c = 0; c < 3; ++c) {
      const float a0 = na[3 * x0 + c] + wa[3 * x0 + c], a1 = na[3 * x1 + c] + wa[3 * x1 + c];
      const float b0 = nb[3 * x0 + c] + wb[3 * x0 + c], b1 = nb[3 * x1 + c] + wb[3 * x1 + c];
      const float s = (1 - fy) * ((1 - fx) * a0 + fx * a1) + fy * ((1 - fx) * b0 + fx * b1);
      dst[c] = hit_u[i][c] + s;
    }
    v.row_hit_first[y] = std::min(v.row_hit_first[y], x);
    v.row_hit_last[y] = std::max(v.row_hit_last[y], x);
  }
  addStage(&RenderTimings::compose_ms, t0);
}

void StereoRenderer::composeAndExpose(int vi, const Exposure& e, uint64_t seed, cv::Mat* out_8u,
                                      cv::Mat* radiance) {
  View& v = *views_[vi];
  out_8u->create(v.h, v.w, CV_8UC3);
  if (radiance) radiance->create(v.h, v.w, CV_32FC3);
  const int n_row = 3 * v.w;
  const bool noise = scene_.camera.noise;
  const size_t offset = noise ? sensor_.noiseOffset(seed, static_cast<size_t>(n_row) * v.h) : 0;
  // 2x bilinear upsampling (pixel centres: full x = 2 * half x + 0.5), separably: each
  // half-resolution row is widened once (kept in one of two slots), then each output row
  // is the vertical blend of two widened rows.
  std::vector<float> padded(3 * (v.hw + 2)), row(n_row);
  std::vector<float> wide[2] = {std::vector<float>(n_row), std::vector<float>(n_row)};
  int wide_row[2] = {-1, -1};
  const auto widened = [&](int yh, int keep) -> const float* {
    for (int k = 0; k < 2; ++k)
      if (wide_row[k] == yh) return wide[k].data();
    const int k = wide_row[0] == keep ? 1 : 0;
    const float* src = v.composed_half.ptr<float>(yh);
    std::copy(src, src + 3 * v.hw, padded.begin() + 3);
    std::copy(src, src + 3, padded.begin());
    std::copy(src + 3 * (v.hw - 1), src + 3 * v.hw, padded.begin() + 3 * (v.hw + 1));
    float* out = wide[k].data();
    widenRow(padded.data(), v.hw, out);
    wide_row[k] = yh;
    return out;
  };
  for (int y = 0; y < v.h; ++y) {
    const float sy = std::clamp((y + 0.5f) * 0.5f - 0.5f, 0.0f, v.hh - 1.0f);
    const int y0 = static_cast<int>(sy), y1 = std::min(y0 + 1, v.hh - 1);
    const float fy = sy - y0;
    const float* a = widened(y0, y1);
    const float* b = widened(y1, y0);
    blendRows(a, b, fy, n_row, row.data());
    {
      const size_t base = static_cast<size_t>(y) * v.w;
      for (int x = v.row_hit_first[y]; x <= v.row_hit_last[y]; ++x)
        if (v.zbuf[base + x] != kInf) {
          const Bgr& h = v.hit_j[base + x];
          row[3 * x] = h[0], row[3 * x + 1] = h[1], row[3 * x + 2] = h[2];
        }
    }
    if (radiance) std::copy(row.begin(), row.end(), radiance->ptr<float>(y));
    sensor_.exposeRow(row.data(), n_row, e, noise, offset + static_cast<size_t>(y) * n_row,
                      out_8u->ptr<uint8_t>(y));
  }
  for (const auto& hit : v.hits) v.zbuf[hit.idx] = kInf;
}

}  // namespace vdock::sim
