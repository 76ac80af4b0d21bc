#include "datasets/annotation_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "datasets/inria_dataset.h"
#include "datasets/list_file.h"

namespace lookout::datasets {

namespace {

[[noreturn]] void Bad(const std::filesystem::path& f, int line, const std::string& why) {
  throw std::runtime_error(f.string() + ":" + std::to_string(line) + ": " + why);
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  // Plain CSV with optional double quotes around a field ("" inside is a quote).
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  for (auto& s : out) s = Trim(s);
  return out;
}

double Number(const std::string& s, const std::filesystem::path& f, int line, const char* what) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size() || !std::isfinite(v))
    Bad(f, line, std::string("bad ") + what + " '" + s + "'");
  return v;
}

std::filesystem::path Resolve(const std::filesystem::path& root, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : root / path;
}

std::vector<AnnotatedImage> ReadCsv(const std::filesystem::path& file,
                                    const std::filesystem::path& root) {
  std::istringstream in(ReadFile(file));
  std::vector<AnnotatedImage> out;
  std::map<std::string, size_t> index;
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    auto f = SplitCsv(t);
    if (!header) {
      std::string h = t;
      h.erase(std::remove(h.begin(), h.end(), ' '), h.end());
      if (h != "image,x,y,width,height,label")
        Bad(file, n, "expected the header 'image,x,y,width,height,label'");
      header = true;
      continue;
    }
    if (f.size() != 6) Bad(file, n, "expected 6 fields, found " + std::to_string(f.size()));
    if (f[0].empty()) Bad(file, n, "empty image name");
    auto [it, added] = index.try_emplace(f[0], out.size());
    if (added) out.push_back({Resolve(root, f[0]), {}, {}, file.string() + ":" + std::to_string(n)});
    AnnotatedImage& img = out[it->second];
    const bool none = f[1].empty() && f[2].empty() && f[3].empty() && f[4].empty();
    if (none && f[5].empty()) continue;
    if (f[5] != "person" && f[5] != "ignore")
      Bad(file, n, "label '" + f[5] + "' is neither 'person' nor 'ignore'");
    const cv::Rect2d box(Number(f[1], file, n, "x"), Number(f[2], file, n, "y"),
                         Number(f[3], file, n, "width"), Number(f[4], file, n, "height"));
    if (!(box.width > 0 && box.height > 0)) Bad(file, n, "box width and height must be > 0");
    (f[5] == "person" ? img.boxes : img.ignore).push_back(box);
  }
  if (!header) Bad(file, std::max(n, 1), "empty annotation file (no header)");
  return out;
}

std::vector<AnnotatedImage> ReadJson(const std::filesystem::path& file,
                                     const std::filesystem::path& root) {
  const std::string text = ReadFile(file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const size_t byte = std::min(text.size(), size_t(e.byte));
    const int line = 1 + int(std::count(text.begin(), text.begin() + byte, '\n'));
    Bad(file, line, std::string("JSON syntax error: ") + e.what());
  }
  // Locate an element's line by searching for the n-th "file" key: good enough to point
  // a person at the entry, since each entry has exactly one.
  auto line_of_entry = [&](size_t k) {
    size_t pos = 0;
    for (size_t i = 0; i <= k; ++i) {
      const size_t p = text.find("\"file\"", pos);
      if (p == std::string::npos) return 1;
      pos = p + 1;
    }
    return 1 + int(std::count(text.begin(), text.begin() + pos, '\n'));
  };
  if (!j.is_object() || !j.contains("images") || !j["images"].is_array())
    Bad(file, 1, "expected an object with an array \"images\"");
  std::vector<AnnotatedImage> out;
  const auto& images = j["images"];
  for (size_t k = 0; k < images.size(); ++k) {
    const auto& e = images[k];
    const std::string where = "images[" + std::to_string(k) + "]";
    const int line = line_of_entry(k);
    if (!e.is_object() || !e.contains("file") || !e["file"].is_string())
      Bad(file, line, where + ": needs a string \"file\"");
    AnnotatedImage img{Resolve(root, e["file"].get<std::string>()), {}, {},
                       file.string() + ":" + std::to_string(line)};
    for (const char* key : {"boxes", "ignore"}) {
      if (!e.contains(key)) continue;
      const auto& arr = e[key];
      if (!arr.is_array()) Bad(file, line, where + "." + key + ": must be an array");
      for (size_t b = 0; b < arr.size(); ++b) {
        const auto& v = arr[b];
        const std::string w = where + "." + key + "[" + std::to_string(b) + "]";
        if (!v.is_array() || v.size() != 4 ||
            !std::all_of(v.begin(), v.end(), [](const auto& x) { return x.is_number(); }))
          Bad(file, line, w + ": must be [x, y, width, height]");
        const cv::Rect2d box(v[0].get<double>(), v[1].get<double>(), v[2].get<double>(),
                             v[3].get<double>());
        if (!(box.width > 0 && box.height > 0)) Bad(file, line, w + ": width and height must be > 0");
        (std::string(key) == "boxes" ? img.boxes : img.ignore).push_back(box);
      }
    }
    out.push_back(std::move(img));
  }
  return out;
}

}  // namespace

namespace {

// A PASCAL v1 file as an AnnotatedImage: its image relative to root, every box a person.
AnnotatedImage FromPascal(const std::filesystem::path& annotation, const std::filesystem::path& root,
                          const std::string& source) {
  const PascalAnnotation a = ReadPascalAnnotation(annotation);
  if (a.image_filename.empty())
    throw std::runtime_error(annotation.string() + ": no 'Image filename' line (listed at " +
                             source + ")");
  AnnotatedImage img;
  const std::filesystem::path name(a.image_filename);
  img.path = name.is_absolute() ? name : root / name;
  img.boxes = a.boxes;
  img.source = annotation.string();
  return img;
}

std::vector<AnnotatedImage> ReadPascalList(const std::filesystem::path& list,
                                           const std::filesystem::path& root) {
  std::vector<AnnotatedImage> out;
  for (const ListEntry& e : ReadListFile(list, list.parent_path()))
    out.push_back(FromPascal(e.path, root, list.string() + ":" + std::to_string(e.line)));
  return out;
}

std::vector<AnnotatedImage> ReadPascalFolder(const std::filesystem::path& folder,
                                             const std::filesystem::path& image_root) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == ".txt") files.push_back(e.path());
  if (files.empty()) throw std::runtime_error(folder.string() + ": no PASCAL v1 .txt annotation files");
  std::sort(files.begin(), files.end());
  const auto root = image_root.empty() ? folder : image_root;
  std::vector<AnnotatedImage> out;
  for (const auto& f : files) out.push_back(FromPascal(f, root, folder.string()));
  return out;
}

}  // namespace

std::vector<AnnotatedImage> ReadAnnotationFile(const std::filesystem::path& file,
                                               const std::filesystem::path& image_root) {
  const auto root = image_root.empty() ? file.parent_path() : image_root;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (std::filesystem::is_directory(file)) return ReadPascalFolder(file, image_root);
  if (ext == ".csv") return ReadCsv(file, root);
  if (ext == ".json") return ReadJson(file, root);
  if (ext == ".lst") return ReadPascalList(file, root);
  throw std::runtime_error(file.string() +
                           ": unknown annotation format (use .csv, .json, a .lst of PASCAL v1 "
                           "files or a folder of them)");
}

}  // namespace lookout::datasets
