#include "hgi/sim/texture_bank.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace hgi::sim {

namespace {
bool IsPowerOfTwo(int v) { return v > 0 && (v & (v - 1)) == 0; }
}  // namespace

MipTexture::MipTexture(const cv::Mat& level0) {
  if (level0.type() != CV_8UC1 || !IsPowerOfTwo(level0.cols) || !IsPowerOfTwo(level0.rows))
    throw std::invalid_argument("MipTexture: need CV_8UC1 with power-of-two sides");
  levels_.push_back(level0.clone());
  while (levels_.back().cols > 1 || levels_.back().rows > 1) {
    const cv::Mat& prev = levels_.back();
    cv::Mat next;
    cv::resize(prev, next, cv::Size(std::max(1, prev.cols / 2), std::max(1, prev.rows / 2)), 0, 0,
               cv::INTER_AREA);
    levels_.push_back(next);
  }
}

int TextureBank::add(const cv::Mat& level0) {
  textures_.emplace_back(level0);
  return size() - 1;
}

int TextureBank::reserve(int count) {
  const int first = size();
  const cv::Mat placeholder(1, 1, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < count; ++i) textures_.emplace_back(placeholder);
  return first;
}

void TextureBank::set(int id, const cv::Mat& level0) {
  textures_[static_cast<std::size_t>(id)] = MipTexture(level0);
}

std::size_t TextureBank::bytes() const {
  std::size_t total = 0;
  for (const auto& t : textures_)
    for (int i = 0; i < t.levelCount(); ++i) total += t.level(i).total();
  return total;
}

int PowerOfTwoAtLeast(double value, int lo, int hi) {
  int v = lo;
  while (v < value && v < hi) v *= 2;
  return v;
}

}  // namespace hgi::sim
