#include "datasets/inria_dataset.h"

#include <algorithm>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace lookout::datasets {

namespace {
[[noreturn]] void Malformed(const std::filesystem::path& f, int line, const std::string& why) {
  throw std::runtime_error(f.string() + ":" + std::to_string(line) + ": " + why);
}

bool StartsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }
}  // namespace

PascalAnnotation ReadPascalAnnotation(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open annotation file");
  static const std::regex kName(R"re(^Image filename\s*:\s*"([^"]+)"\s*$)re");
  static const std::regex kSize(R"re(^Image size \(X x Y x C\)\s*:\s*(\d+)\s*x\s*(\d+)\s*x\s*(\d+)\s*$)re");
  static const std::regex kBox(
      R"re(^Bounding box for object (\d+) "[^"]*" \(Xmin, Ymin\) - \(Xmax, Ymax\)\s*:\s*)re"
      R"re(\(\s*(-?\d+)\s*,\s*(-?\d+)\s*\)\s*-\s*\(\s*(-?\d+)\s*,\s*(-?\d+)\s*\)\s*$)re");
  static const std::regex kOrigin(
      R"re(^#\s*Top left pixel co-ordinates\s*:\s*\(\s*(-?\d+)\s*,\s*(-?\d+)\s*\)\s*$)re");
  PascalAnnotation a;
  std::string line;
  int n = 0;
  std::smatch m;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (StartsWith(line, "# Top left pixel")) {
      if (!std::regex_match(line, m, kOrigin) || m[1].length() > 6 || m[2].length() > 6)
        Malformed(file, n, "malformed 'Top left pixel co-ordinates' line");
      a.origin = {std::stoi(m[1]), std::stoi(m[2])};
    } else if (StartsWith(line, "Image filename")) {
      if (!std::regex_match(line, m, kName)) Malformed(file, n, "malformed 'Image filename' line");
      a.image_filename = m[1];
    } else if (StartsWith(line, "Image size")) {
      if (!std::regex_match(line, m, kSize)) Malformed(file, n, "malformed 'Image size' line");
      a.image_size = {std::stoi(m[1]), std::stoi(m[2])};
    } else if (StartsWith(line, "Bounding box for object")) {
      if (!std::regex_match(line, m, kBox))
        Malformed(file, n, "malformed 'Bounding box' line (expected '... (Xmin, Ymin) - "
                           "(Xmax, Ymax) : (x0, y0) - (x1, y1)')");
      for (int k = 2; k <= 5; ++k)
        if (m[k].length() > 9) Malformed(file, n, "bounding box co-ordinate out of range");
      const int x0 = std::stoi(m[2]), y0 = std::stoi(m[3]), x1 = std::stoi(m[4]),
                y1 = std::stoi(m[5]);
      if (x1 < x0 || y1 < y0) Malformed(file, n, "bounding box with Xmax < Xmin or Ymax < Ymin");
      a.boxes.emplace_back(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    }
  }
  if (in.bad()) throw std::runtime_error(file.string() + ": read error");
  // The origin may come after the boxes: applied once, at the end.
  for (cv::Rect2d& b : a.boxes) b.x -= a.origin.x, b.y -= a.origin.y;
  return a;
}

std::vector<AnnotatedImage> ReadInriaImages(const std::filesystem::path& root,
                                            const std::string& split,
                                            std::vector<std::string>* problems) {
  std::vector<AnnotatedImage> out;
  const auto pos_list = root / split / "pos.lst";
  const auto neg_list = root / split / "neg.lst";
  for (const auto& e : ReadListFile(pos_list, root)) {
    const auto ann = root / split / "annotations" / (e.path.stem().string() + ".txt");
    const std::string source = pos_list.string() + ":" + std::to_string(e.line);
    if (!std::filesystem::exists(ann)) {
      if (problems) problems->push_back(e.path.string() + " (" + source + "): no annotation file " + ann.string());
      continue;
    }
    AnnotatedImage img;
    img.path = e.path;
    img.boxes = ReadPascalAnnotation(ann).boxes;
    img.source = source;
    out.push_back(std::move(img));
  }
  if (std::filesystem::exists(neg_list))
    for (const auto& e : ReadListFile(neg_list, root))
      out.push_back({e.path, {}, {}, neg_list.string() + ":" + std::to_string(e.line)});
  return out;
}

std::vector<ListEntry> ListInriaCrops(const std::filesystem::path& root,
                                      const std::string& split) {
  const auto dir = root / (split == "Test" ? "70X134H96" : "96X160H96") / split / "pos";
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error(dir.string() + ": no such crop folder");
  std::vector<std::filesystem::path> files;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    std::string ext = f.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".ppm") files.push_back(f.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<ListEntry> out;
  for (size_t i = 0; i < files.size(); ++i) out.push_back({files[i], int(i + 1)});
  return out;
}

}  // namespace lookout::datasets
