#include "learn/learned_connector_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "learn/connector_net.h"

namespace vdock {

namespace {

// One convolution with its BatchNorm folded in (w' = w g / sqrt(v + eps),
// b' = beta - mean g / sqrt(v + eps)) and whether a ReLU follows.
struct FoldedConv {
  torch::Tensor weight, bias;
  std::vector<int64_t> stride, padding, dilation;
  bool relu = false;
};

std::vector<FoldedConv> fold(const torch::nn::Sequential& seq) {
  std::vector<FoldedConv> out;
  const auto children = seq->children();
  for (size_t i = 0; i < children.size(); ++i) {
    const auto* conv = children[i]->as<torch::nn::Conv2dImpl>();
    if (!conv) continue;
    FoldedConv f;
    f.weight = conv->weight.detach().clone();
    f.bias = conv->bias.defined() ? conv->bias.detach().clone()
                                  : torch::zeros({f.weight.size(0)}, torch::kFloat32);
    const auto& o = conv->options;
    f.stride = {o.stride()->at(0), o.stride()->at(1)};
    f.dilation = {o.dilation()->at(0), o.dilation()->at(1)};
    const auto& pad = c10::get<torch::ExpandingArray<2>>(o.padding());
    f.padding = {pad->at(0), pad->at(1)};
    size_t next = i + 1;
    if (next < children.size()) {
      if (const auto* bn = children[next]->as<torch::nn::BatchNorm2dImpl>()) {
        const torch::Tensor g =
            bn->weight.detach() / torch::sqrt(bn->running_var + bn->options.eps());
        f.weight = f.weight * g.view({-1, 1, 1, 1});
        f.bias = bn->bias.detach() + (f.bias - bn->running_mean) * g;
        ++next;
      }
    }
    f.relu = next < children.size() && children[next]->as<torch::nn::ReLUImpl>() != nullptr;
    f.weight = f.weight.contiguous();
    out.push_back(std::move(f));
  }
  return out;
}

torch::Tensor run(const std::vector<FoldedConv>& layers, torch::Tensor x) {
  for (const auto& l : layers) {
    // oneDNN directly: for a single image libtorch's dispatcher picks the im2col path
    // over the distribution's reference BLAS, ~50x slower at these sizes.
    x = at::mkldnn_convolution(x, l.weight, l.bias, l.padding, l.stride, l.dilation, 1);
    if (l.relu) x = torch::relu_(x);
  }
  return x;
}

}  // namespace

struct LearnedConnectorDetector::Network {
  learn::ConnectorNet net;
  std::vector<FoldedConv> stem, context, fuse, head;

  void foldLayers() {
    stem = fold(net->stem);
    context = fold(net->context);
    fuse = fold(net->fuse);
    head = fold(torch::nn::Sequential(net->head));
  }
  torch::Tensor forward(const torch::Tensor& x) const {
    const torch::Tensor a = run(stem, x);
    torch::Tensor b = run(context, a);
    b = torch::nn::functional::interpolate(b, torch::nn::functional::InterpolateFuncOptions()
                                                  .size(std::vector<int64_t>{a.size(2), a.size(3)})
                                                  .mode(torch::kNearest));
    return run(head, run(fuse, torch::cat({a, b}, 1)));
  }
};

namespace {

std::string firstLine(const std::string& s) {
  const auto pos = s.find('\n');
  return pos == std::string::npos ? s : s.substr(0, pos);
}

int symmetryOrder(const ConnectorModel& model) {
  return std::max(1, static_cast<int>(std::lround(360.0 / model.slotSymmetryDeg())));
}

}  // namespace

double connectorNetScale(const cv::Size& image_size) {
  return static_cast<double>(kConnectorNetInputWidth) / image_size.width;
}

cv::Mat connectorNetInput(const cv::Mat& image) {
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = image;
  const double s = connectorNetScale(image.size());
  const int rows = static_cast<int>(std::lround(image.rows * s));
  // INTER_AREA with fx = fy = s keeps the pixel mapping (p + 0.5) s - 0.5 on both axes.
  cv::Mat small;
  cv::resize(gray, small, cv::Size(kConnectorNetInputWidth, rows), s, s, cv::INTER_AREA);
  const int padded = (rows + 7) / 8 * 8;
  if (padded != rows)
    cv::copyMakeBorder(small, small, 0, padded - rows, 0, 0, cv::BORDER_REPLICATE);
  return small.isContinuous() ? small : small.clone();
}

LearnedConnectorDetector LearnedConnectorDetector::load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    throw InputError(path.string(), "", "connector detector model not found");
  LearnedConnectorDetector d;
  d.path_ = path;
  d.net_ = std::make_shared<Network>();
  try {
    torch::load(d.net_->net, path.string());
  } catch (const std::exception& e) {
    throw InputError(path.string(), "",
                     "not a vdock connector detector model (" + firstLine(e.what()) + ")");
  }
  const torch::Tensor f = d.net_->net->format;
  if (f.numel() != 4 || f[0].item<float>() != learn::kNetFormatVersion ||
      f[1].item<float>() != kConnectorNetInputWidth)
    throw InputError(path.string(), "format",
                     "not a connector detector model of format " +
                         std::to_string(learn::kNetFormatVersion) + " (untrained or foreign file)");
  d.net_->net->eval();
  d.net_->foldLayers();
  return d;
}

std::vector<CoarseConnector> LearnedConnectorDetector::candidates(const cv::Mat& image,
                                                                  const ConnectorModel& model,
                                                                  int max_count) const {
  const cv::Mat input = connectorNetInput(image);
  torch::InferenceMode guard;
  const torch::Tensor out = net_->forward(learn::netInputTensor(input)).contiguous();
  const int h = static_cast<int>(out.size(2)), w = static_cast<int>(out.size(3));
  const float* p = out.data_ptr<float>();
  auto at = [&](int ch, int i, int j) { return p[(ch * h + i) * w + j]; };
  // Local maxima of the heat map (3x3), strongest first.
  struct Peak {
    float logit;
    int i, j;
  };
  std::vector<Peak> peaks;
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      bool is_max = true;
      for (int di = -1; di <= 1 && is_max; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          const int y = i + di, x = j + dj;
          if ((di || dj) && y >= 0 && y < h && x >= 0 && x < w && at(0, y, x) > at(0, i, j)) {
            is_max = false;
            break;
          }
        }
      if (is_max) peaks.push_back({at(0, i, j), i, j});
    }
  std::sort(peaks.begin(), peaks.end(),
            [](const Peak& a, const Peak& b) { return a.logit > b.logit; });
  if (peaks.size() > static_cast<size_t>(std::max(1, max_count)))
    peaks.resize(std::max(1, max_count));
  const double s = connectorNetScale(image.size());
  const int n = symmetryOrder(model);
  std::vector<CoarseConnector> result;
  for (const Peak& pk : peaks) {
    const int bi = pk.i, bj = pk.j;
    CoarseConnector c;
    c.score = 1.0 / (1.0 + std::exp(-at(0, bi, bj)));
    // Grid coordinate g = (p_input + 0.5) / stride = (p_frame + 0.5) s / stride.
    const double gx = bj + at(1, bi, bj), gy = bi + at(2, bi, bj);
    c.center_px = Eigen::Vector2d(gx * learn::kNetOutputStride / s - 0.5,
                                  gy * learn::kNetOutputStride / s - 0.5);
    const double r = std::exp(std::clamp<double>(at(3, bi, bj), -2.0, 6.0)) / s;
    const double e1 = at(4, bi, bj), e2 = at(5, bi, bj);
    const double e = std::min(0.6, std::hypot(e1, e2));
    const double theta = 0.5 * std::atan2(e2, e1);
    const double a = r * std::sqrt((1 + e) / (1 - e)), b = r * std::sqrt((1 - e) / (1 + e));
    c.rim_ellipse = cv::RotatedRect(
        cv::Point2f(static_cast<float>(c.center_px.x()), static_cast<float>(c.center_px.y())),
        cv::Size2f(static_cast<float>(2 * a), static_cast<float>(2 * b)),
        static_cast<float>(theta * 180.0 / std::numbers::pi));
    const double psi = std::atan2(at(7, bi, bj), at(6, bi, bj)) / n;
    for (const double a_deg : model.slot_angles_deg)
      c.slot_angle_rad.push_back(
          std::remainder(psi + a_deg * std::numbers::pi / 180.0, 2 * std::numbers::pi));
    c.found = c.score >= options_.min_score;
    result.push_back(std::move(c));
  }
  return result;
}

CoarseConnector LearnedConnectorDetector::coarse(const cv::Mat& image,
                                                 const ConnectorModel& model) const {
  return candidates(image, model, 1).front();
}

LearnedConnectorResult LearnedConnectorDetector::detectWithDetails(
    const cv::Mat& image, const ConnectorModel& model) const {
  LearnedConnectorResult r;
  const std::vector<CoarseConnector> found = candidates(image, model, options_.max_candidates);
  r.coarse = found.front();
  if (!r.coarse.found) return r;
  if (options_.refine) {
    // Every peak above min_score is refined; the best refined score (edge coverage
    // times slot contrast) wins, so a slot-less ring that drew the strongest peak loses
    // to the connector.
    for (const CoarseConnector& c : found) {
      if (!c.found) break;
      ConnectorDetection d = refineConnectorDetection(image, model, c.rim_ellipse, c.slot_angle_rad,
                                                      options_.refinement);
      if (d.detected && (!r.refined || d.score > r.detection.score)) {
        r.detection = std::move(d);
        r.coarse = c;
        r.refined = true;
      }
    }
    if (r.refined) return r;
  }
  if (!options_.refine || options_.fallback_to_coarse) {
    // The network's own ellipses (bore = rim scaled by the model's ratio) and slots.
    ConnectorDetection& d = r.detection;
    d = ConnectorDetection{};
    d.detected = true;
    d.rim_ellipse = r.coarse.rim_ellipse;
    const double ratio = model.boreRadiusMm() / model.outerRadiusMm();
    d.bore_ellipse = d.rim_ellipse;
    d.bore_ellipse.size.width *= static_cast<float>(ratio);
    d.bore_ellipse.size.height *= static_cast<float>(ratio);
    d.center_px = r.coarse.center_px;
    const double t = d.rim_ellipse.angle * std::numbers::pi / 180.0;
    const Eigen::Vector2d ax(std::cos(t), std::sin(t)), ay(-std::sin(t), std::cos(t));
    auto onEllipse = [&](const cv::RotatedRect& e, double phi) {
      // The point at image angle phi from the centre.
      const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
      const double A = 0.5 * e.size.width, B = 0.5 * e.size.height;
      const double cu = u.dot(ax), su = u.dot(ay);
      const double rho = 1.0 / std::sqrt(cu * cu / (A * A) + su * su / (B * B));
      return Eigen::Vector2d(d.center_px + rho * u);
    };
    std::vector<double> slots = r.coarse.slot_angle_rad;
    std::sort(slots.begin(), slots.end());
    for (const double phi : slots) {
      d.slot_px.push_back(onEllipse(d.rim_ellipse, phi));
      d.slot_inner_px.push_back(onEllipse(d.bore_ellipse, phi));
      d.slot_angle_rad.push_back(phi);
    }
    for (int k = 0; k < 90; ++k) {
      const double phi = 2 * std::numbers::pi * k / 90;
      d.rim_edge_px.push_back(onEllipse(d.rim_ellipse, phi));
      d.bore_edge_px.push_back(onEllipse(d.bore_ellipse, phi));
    }
    d.score = 0.5 * r.coarse.score;
    d.edge_sigma_px = options_.coarse_sigma_px;
  }
  return r;
}

ConnectorDetection LearnedConnectorDetector::detect(const cv::Mat& image,
                                                    const ConnectorModel& model) const {
  return detectWithDetails(image, model).detection;
}

std::filesystem::path defaultConnectorDetectorPath(const std::filesystem::path& exe_path) {
  const std::string name = "connector_detector.pt";
  if (const char* dir = std::getenv("VDOCK_MODEL_DIR")) return std::filesystem::path(dir) / name;
  {
    std::error_code ec;
    const auto exe = std::filesystem::canonical(
        exe_path.empty() ? std::filesystem::path("/proc/self/exe") : exe_path, ec);
    if (!ec) {
      for (const auto& base : {exe.parent_path(), exe.parent_path().parent_path()}) {
        const auto p = base / "data" / "models" / name;
        if (std::filesystem::exists(p)) return p;
      }
    }
  }
  return std::filesystem::path(VDOCK_SOURCE_DIR) / "data" / "models" / name;
}

double LearnedConnectorDetector::foldedNetworkDeviation() const {
  torch::InferenceMode guard;
  torch::manual_seed(1);
  const torch::Tensor x = torch::randn({1, 1, 120, kConnectorNetInputWidth});
  return (net_->forward(x) - net_->net->forward(x)).abs().max().item<double>();
}

void setTorchThreads(int threads) { torch::set_num_threads(std::max(1, threads)); }

}  // namespace vdock
