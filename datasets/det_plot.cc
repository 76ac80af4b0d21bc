#include "datasets/det_plot.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/image_file.h"

namespace lookout::datasets {

void DetPlotOptions::Validate() const {
  if (!(x_min > 0 && x_max > x_min))
    throw std::invalid_argument("DET plot option x_min/x_max: need 0 < x_min < x_max");
  if (!(y_min > 0 && y_max > y_min && y_max <= 1.0))
    throw std::invalid_argument("DET plot option y_min/y_max: need 0 < y_min < y_max <= 1");
  if (width < 300 || height < 240)
    throw std::invalid_argument("DET plot option width/height: at least 300 x 240");
}

namespace {

// Distinct colours (BGR) for up to eight curves, then repeated with dashes.
const cv::Scalar kColours[] = {{200, 80, 20},  {30, 30, 220}, {40, 160, 40}, {160, 40, 160},
                               {0, 140, 230},  {120, 120, 0}, {90, 90, 90},  {20, 200, 200}};

std::string DecadeLabel(int e) {
  if (e == 0) return "1";
  return "1e" + std::to_string(e);
}

}  // namespace

void WriteDetPlot(const std::filesystem::path& png, const std::vector<DetCurve>& curves,
                  const DetPlotOptions& o) {
  o.Validate();
  cv::Mat img(o.height, o.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = o.title.empty() ? 20 : 44, bottom = 60;
  const cv::Rect area(left, top, o.width - left - right, o.height - top - bottom);
  const double lx0 = std::log10(o.x_min), lx1 = std::log10(o.x_max);
  const double ly0 = std::log10(o.y_min), ly1 = std::log10(o.y_max);
  auto X = [&](double v) {
    const double l = std::clamp(std::log10(std::max(v, o.x_min)), lx0, lx1);
    return area.x + (l - lx0) / (lx1 - lx0) * area.width;
  };
  auto Y = [&](double v) {
    const double l = std::clamp(std::log10(std::max(v, o.y_min)), ly0, ly1);
    return area.y + area.height - (l - ly0) / (ly1 - ly0) * area.height;
  };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar grid_major(200, 200, 200), grid_minor(235, 235, 235), ink(0, 0, 0);

  // Grid: minor lines at 2..9 x 10^e, major (labelled) lines at the decades.
  for (int e = int(std::floor(lx0)); e <= int(std::ceil(lx1)); ++e)
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (v < o.x_min * 0.999 || v > o.x_max * 1.001) continue;
      const int x = int(std::lround(X(v)));
      cv::line(img, {x, area.y}, {x, area.y + area.height}, m == 1 ? grid_major : grid_minor, 1);
      if (m == 1) {
        const std::string t = DecadeLabel(e);
        int base = 0;
        const cv::Size ts = cv::getTextSize(t, font, 0.5, 1, &base);
        cv::putText(img, t, {x - ts.width / 2, area.y + area.height + 20}, font, 0.5, ink, 1,
                    cv::LINE_AA);
      }
    }
  for (int e = int(std::floor(ly0)); e <= int(std::ceil(ly1)); ++e)
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (v < o.y_min * 0.999 || v > o.y_max * 1.001) continue;
      const int y = int(std::lround(Y(v)));
      const bool labelled = m == 1 || m == 2 || m == 5;
      cv::line(img, {area.x, y}, {area.x + area.width, y}, m == 1 ? grid_major : grid_minor, 1);
      if (labelled) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%g", v);
        int base = 0;
        const cv::Size ts = cv::getTextSize(buf, font, m == 1 ? 0.5 : 0.4, 1, &base);
        cv::putText(img, buf, {area.x - ts.width - 6, y + ts.height / 2}, font,
                    m == 1 ? 0.5 : 0.4, ink, 1, cv::LINE_AA);
      }
    }
  cv::rectangle(img, area, ink, 1);

  // Axis labels and title.
  {
    int base = 0;
    const cv::Size ts = cv::getTextSize(o.x_label, font, 0.55, 1, &base);
    cv::putText(img, o.x_label, {area.x + (area.width - ts.width) / 2, o.height - 15}, font,
                0.55, ink, 1, cv::LINE_AA);
    const std::string yl = "miss rate";
    const cv::Size ys = cv::getTextSize(yl, font, 0.55, 1, &base);
    cv::Mat label(ys.height + base + 6, ys.width + 6, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, yl, {3, ys.height + 2}, font, 0.55, ink, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = area.y + (area.height - rotated.rows) / 2;
    if (y0 >= 0 && y0 + rotated.rows <= img.rows) rotated.copyTo(img(cv::Rect(4, y0, rotated.cols, rotated.rows)));
    if (!o.title.empty()) {
      const cv::Size tt = cv::getTextSize(o.title, font, 0.6, 1, &base);
      cv::putText(img, o.title, {(o.width - tt.width) / 2, 28}, font, 0.6, ink, 1, cv::LINE_AA);
    }
  }

  // Curves, clipped to the plotting area.
  cv::Mat plot = img(area);
  const cv::Point shift(area.x, area.y);
  for (size_t c = 0; c < curves.size(); ++c) {
    const cv::Scalar colour = kColours[c % 8];
    std::vector<cv::Point> poly;
    double prev_miss = -1;
    for (const auto& p : curves[c].points) {
      const int x = int(std::lround(X(p.false_positives))) - shift.x;
      if (prev_miss >= 0) poly.push_back({x, int(std::lround(Y(prev_miss))) - shift.y});
      poly.push_back({x, int(std::lround(Y(p.miss_rate))) - shift.y});
      prev_miss = p.miss_rate;
    }
    if (!poly.empty() && prev_miss >= 0)
      poly.push_back({area.width, int(std::lround(Y(prev_miss))) - shift.y});
    if (poly.size() >= 2) cv::polylines(plot, poly, false, colour, 2, cv::LINE_AA);
  }

  // Legend, bottom left inside the axes (DET curves rise to the top left).
  if (!curves.empty()) {
    int base = 0, w = 0;
    for (const auto& c : curves) w = std::max(w, cv::getTextSize(c.label, font, 0.5, 1, &base).width);
    const int row = 22, h = int(curves.size()) * row + 10;
    const cv::Rect box(area.x + 10, area.y + area.height - h - 10, w + 50, h);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(150, 150, 150), 1);
    for (size_t c = 0; c < curves.size(); ++c) {
      const int y = box.y + 16 + int(c) * row;
      cv::line(img, {box.x + 8, y - 4}, {box.x + 36, y - 4}, kColours[c % 8], 2, cv::LINE_AA);
      cv::putText(img, curves[c].label, {box.x + 42, y}, font, 0.5, ink, 1, cv::LINE_AA);
    }
  }

  WriteImageAtomically(png, img);
}

void WriteDetCsv(const std::filesystem::path& csv, const std::vector<DetCurve>& curves) {
  std::ostringstream s;
  s << "curve,false_positives,miss_rate\n";
  char buf[64];
  for (const auto& c : curves) {
    std::string label = c.label;
    std::replace(label.begin(), label.end(), '"', '\'');
    for (const auto& p : c.points) {
      std::snprintf(buf, sizeof buf, ",%.9g,%.9g\n", p.false_positives, p.miss_rate);
      s << '"' << label << '"' << buf;
    }
  }
  WriteFileAtomically(csv, s.str());
}

}  // namespace lookout::datasets
