#include "learn/connector_net.h"

#include <opencv2/core.hpp>

namespace vdock::learn {
namespace {

namespace nn = torch::nn;

// Appends conv 3x3 (no bias), BatchNorm and ReLU to `seq`.
void convBnRelu(nn::Sequential& seq, int in, int out, int stride, int dilation = 1) {
  seq->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, 3)
                                .stride(stride)
                                .padding(dilation)
                                .dilation(dilation)
                                .bias(false)));
  seq->push_back(nn::BatchNorm2d(out));
  seq->push_back(nn::ReLU());
}

}  // namespace

ConnectorNetImpl::ConnectorNetImpl() {
  nn::Sequential s, c, f;
  convBnRelu(s, 1, 8, 2);
  convBnRelu(s, 8, 16, 2);
  convBnRelu(s, 16, 24, 1);
  convBnRelu(c, 24, 32, 2);
  convBnRelu(c, 32, 32, 1, 2);
  convBnRelu(c, 32, 32, 1, 4);
  f->push_back(nn::Conv2d(nn::Conv2dOptions(24 + 32, 24, 1).bias(false)));
  f->push_back(nn::BatchNorm2d(24));
  f->push_back(nn::ReLU());
  convBnRelu(f, 24, 24, 1);
  stem = register_module("stem", s);
  context = register_module("context", c);
  fuse = register_module("fuse", f);
  head = register_module("head", nn::Conv2d(nn::Conv2dOptions(24, kNetChannels, 1)));
  // A low initial centre probability (CenterNet's prior of 0.1 % per cell).
  torch::NoGradGuard no_grad;
  head->bias[0].fill_(-6.0);
  // Log radius: start near a rim of 12 input pixels (45 frame pixels at 400 mm).
  head->bias[3].fill_(2.5);
  format = register_buffer("format", torch::zeros({4}, torch::kFloat32));
}

torch::Tensor ConnectorNetImpl::forward(torch::Tensor x) {
  const torch::Tensor a = stem->forward(x);
  torch::Tensor b = context->forward(a);
  b = nn::functional::interpolate(b, nn::functional::InterpolateFuncOptions()
                                         .size(std::vector<int64_t>{a.size(2), a.size(3)})
                                         .mode(torch::kNearest));
  return head->forward(fuse->forward(torch::cat({a, b}, 1)));
}

torch::Tensor netInputTensor(const cv::Mat& net_input) {
  CV_Assert(net_input.type() == CV_8UC1 && net_input.isContinuous());
  cv::Scalar mean, stddev;
  cv::meanStdDev(net_input, mean, stddev);
  cv::Mat f;
  net_input.convertTo(f, CV_32F, 1.0 / std::max(stddev[0], 4.0),
                      -mean[0] / std::max(stddev[0], 4.0));
  return torch::from_blob(f.data, {1, 1, f.rows, f.cols}, torch::kFloat32).clone();
}

}  // namespace vdock::learn
