#include "cascade/scoring/linear_window_scorer.h"

#include <opencv2/objdetect.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"

namespace lookout::scoring {

LinearWindowScorer::LinearWindowScorer(std::string name, std::vector<float> weights,
                                       float bias, const hog::HogOptions& hog,
                                       float threshold)
    : name_(std::move(name)), weights_(std::move(weights)), bias_(bias),
      threshold_(threshold), hog_(hog) {
  hog_.Validate();
  if (static_cast<int>(weights_.size()) != hog_.DescriptorSize())
    throw std::invalid_argument("LinearWindowScorer " + name_ + ": " +
                                std::to_string(weights_.size()) + " weights for a descriptor of " +
                                std::to_string(hog_.DescriptorSize()) + " values");
  const int s = hog_.block_stride / hog_.cell_size;
  for (int bx = 0; bx < hog_.BlocksPerWindowX(); ++bx)
    for (int by = 0; by < hog_.BlocksPerWindowY(); ++by) block_cells_.push_back({bx * s, by * s});
}

float LinearWindowScorer::ScoreDescriptor(const float* d) const {
  float sum = 0.f;
  for (size_t i = 0; i < weights_.size(); ++i) sum += weights_[i] * d[i];
  return sum + bias_;
}

void LinearWindowScorer::ScoreWindows(const hog::HogGrid& grid,
                                      std::vector<float>* scores) const {
  if (!(grid.options() == hog_))
    throw std::invalid_argument("LinearWindowScorer " + name_ + ": grid HOG options (" +
                                grid.options().ToString() + ") differ from the model's (" +
                                hog_.ToString() + ")");
  const int wx = grid.windows_x(), wy = grid.windows_y();
  scores->assign(size_t(wx) * wy, bias_);
  const int bs = hog_.BlockHistogramSize();
  // Block by block: each block's weights (bs contiguous floats) are dotted with the
  // contiguous histograms of the grid, so the inner loop vectorises and the weights of
  // one block stay in L1 while every window position is visited.
  for (size_t b = 0; b < block_cells_.size(); ++b) {
    const float* w = weights_.data() + b * bs;
    const auto [ox, oy] = block_cells_[b];
    for (int cy = 0; cy < wy; ++cy) {
      float* out = scores->data() + size_t(cy) * wx;
      for (int cx = 0; cx < wx; ++cx) {
        const float* h = grid.Block(cx + ox, cy + oy);
        float sum = 0.f;
        for (int k = 0; k < bs; ++k) sum += w[k] * h[k];
        out[cx] += sum;
      }
    }
  }
}

LinearWindowScorer LinearWindowScorer::OpenCvDefaultPeople() {
  std::vector<float> d = cv::HOGDescriptor::getDefaultPeopleDetector();
  const float rho = d.back();
  d.pop_back();
  return LinearWindowScorer("opencv-default", std::move(d), rho,
                            hog::HogOptions::OpenCvCompatible(), 0.f);
}

void LinearWindowScorer::Save(const std::filesystem::path& path) const {
  std::ostringstream s;
  char buf[32];
  auto f = [&](float v) {
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return std::string(buf);
  };
  s << "lookout-linear-scorer 1\n"
    << "name " << name_ << "\n"
    << "hog " << hog_.ToString() << "\n"
    << "bias " << f(bias_) << "\n"
    << "threshold " << f(threshold_) << "\n"
    << "weights " << weights_.size() << "\n";
  for (size_t i = 0; i < weights_.size(); ++i)
    s << f(weights_[i]) << ((i % 9 == 8 || i + 1 == weights_.size()) ? "\n" : " ");
  WriteFileAtomically(path, s.str());
}

namespace {
[[noreturn]] void LoadError(const std::filesystem::path& p, int line, const std::string& why) {
  throw std::runtime_error(p.string() + ":" + std::to_string(line) + ": " + why);
}

float ParseFloat(const std::string& t, const std::filesystem::path& p, int line) {
  size_t used = 0;
  float v = 0.f;
  try {
    v = std::stof(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != t.size() || t.empty()) LoadError(p, line, "not a number: '" + t + "'");
  return v;
}
}  // namespace

LinearWindowScorer LinearWindowScorer::Load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open linear scorer model");
  std::string line, name;
  int n = 0;
  bool header = false, have_hog = false, have_bias = false;
  hog::HogOptions hog;
  float bias = 0.f, threshold = 0.f;
  long expected = -1;
  std::vector<float> w;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    if (expected >= 0) {
      std::string tok;
      while (ls >> tok) w.push_back(ParseFloat(tok, path, n));
      continue;
    }
    std::string key;
    ls >> key;
    std::string rest;
    std::getline(ls, rest);
    if (const auto b = rest.find_first_not_of(' '); b != std::string::npos) rest = rest.substr(b);
    else rest.clear();
    if (!header) {
      if (key != "lookout-linear-scorer")
        LoadError(path, n, "not a lookout linear scorer model (first line should be "
                           "'lookout-linear-scorer 1')");
      if (rest != "1") LoadError(path, n, "unsupported format version '" + rest + "'");
      header = true;
    } else if (key == "name") {
      name = rest;
    } else if (key == "hog") {
      try {
        hog = ParseHogOptions(rest);
        hog.Validate();
      } catch (const std::invalid_argument& e) {
        LoadError(path, n, e.what());
      }
      have_hog = true;
    } else if (key == "bias") {
      bias = ParseFloat(rest, path, n);
      have_bias = true;
    } else if (key == "threshold") {
      threshold = ParseFloat(rest, path, n);
    } else if (key == "weights") {
      if (!have_hog) LoadError(path, n, "'weights' before the 'hog' line");
      expected = std::atol(rest.c_str());
      if (expected != hog.DescriptorSize())
        LoadError(path, n, "weights " + rest + " but the hog options give descriptors of " +
                               std::to_string(hog.DescriptorSize()) + " values");
    } else {
      LoadError(path, n, "unknown key '" + key + "'");
    }
  }
  if (!header) LoadError(path, n, "empty file");
  if (!have_bias) LoadError(path, n, "no 'bias' line");
  if (expected < 0) LoadError(path, n, "no 'weights' line");
  if (static_cast<long>(w.size()) != expected)
    LoadError(path, n, "expected " + std::to_string(expected) + " weights, found " +
                           std::to_string(w.size()) + " (truncated or damaged file?)");
  if (name.empty()) name = path.stem().string();
  return LinearWindowScorer(name, std::move(w), bias, hog, threshold);
}

hog::HogOptions ParseHogOptions(const std::string& text) {
  hog::HogOptions o;
  std::istringstream s(text);
  std::string kv;
  while (s >> kv) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("HOG options: '" + kv + "' is not key=value");
    const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    try {
      size_t used = 0;
      auto integer = [&] { int x = std::stoi(v, &used); if (used != v.size()) throw 0; return x; };
      if (k == "cell") o.cell_size = integer();
      else if (k == "bins") o.bins = integer();
      else if (k == "block") o.block_cells = integer();
      else if (k == "stride") o.block_stride = integer();
      else if (k == "spatial") o.spatial_interpolation = integer() != 0;
      else if (k == "gauss") o.gaussian_block_weight = integer() != 0;
      else if (k == "gamma") o.gamma_correction = integer() != 0;
      else if (k == "clip") { o.l2hys_clip = std::stof(v, &used); if (used != v.size()) throw 0; }
      else if (k == "window") {
        const auto x = v.find('x');
        if (x == std::string::npos) throw 0;
        o.window_width = std::stoi(v.substr(0, x));
        o.window_height = std::stoi(v.substr(x + 1));
      } else {
        throw std::invalid_argument("HOG options: unknown key '" + k + "'");
      }
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).rfind("HOG options", 0) == 0) throw;
      throw std::invalid_argument("HOG options: bad value in '" + kv + "'");
    } catch (...) {
      throw std::invalid_argument("HOG options: bad value in '" + kv + "'");
    }
  }
  return o;
}

}  // namespace lookout::scoring
