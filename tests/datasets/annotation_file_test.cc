#include "datasets/annotation_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

void Write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string ErrorOf(const std::filesystem::path& p) {
  try {
    ReadAnnotationFile(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(AnnotationFileTest, ReadsCsvWithBoxesIgnoreRegionsAndEmptyImages) {
  const auto dir = testing::ScratchDir("csv");
  Write(dir / "a.csv",
        "image,x,y,width,height,label\n"
        "# a comment\n"
        "street.png,10,20,30,60,person\n"
        "empty.png,,,,,\n"
        "street.png,100,0,50,50,ignore\n"
        "\"odd, name.png\",1.5,2,3,4,person\n");
  const auto images = ReadAnnotationFile(dir / "a.csv");
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[0].path, dir / "street.png");
  ASSERT_EQ(images[0].boxes.size(), 1u);
  EXPECT_EQ(images[0].boxes[0], cv::Rect2d(10, 20, 30, 60));
  ASSERT_EQ(images[0].ignore.size(), 1u);
  EXPECT_EQ(images[0].ignore[0], cv::Rect2d(100, 0, 50, 50));
  EXPECT_TRUE(images[1].boxes.empty());
  EXPECT_EQ(images[2].path, dir / "odd, name.png");
  EXPECT_EQ(images[2].boxes[0].x, 1.5);
  // Another image root.
  EXPECT_EQ(ReadAnnotationFile(dir / "a.csv", "/data")[0].path, std::filesystem::path("/data/street.png"));
}

TEST(AnnotationFileTest, MalformedCsvLinesNameFileAndLine) {
  const auto dir = testing::ScratchDir("badcsv");
  const std::string h = "image,x,y,width,height,label\n";
  Write(dir / "label.csv", h + "a.png,1,2,3,4,person\na.png,1,2,3,4,car\n");
  EXPECT_NE(ErrorOf(dir / "label.csv").find("label.csv:3:"), std::string::npos) << ErrorOf(dir / "label.csv");
  Write(dir / "num.csv", h + "a.png,1,two,3,4,person\n");
  EXPECT_NE(ErrorOf(dir / "num.csv").find("num.csv:2: bad y"), std::string::npos);
  Write(dir / "fields.csv", h + "a.png,1,2,3,person\n");
  EXPECT_NE(ErrorOf(dir / "fields.csv").find("fields.csv:2:"), std::string::npos);
  Write(dir / "size.csv", h + "a.png,1,2,0,4,person\n");
  EXPECT_NE(ErrorOf(dir / "size.csv").find("size.csv:2:"), std::string::npos);
  Write(dir / "header.csv", "file,x\n");
  EXPECT_NE(ErrorOf(dir / "header.csv").find("header.csv:1:"), std::string::npos);
  EXPECT_FALSE(ErrorOf(dir / "missing.csv").empty());
  Write(dir / "a.txt", "");
  EXPECT_NE(ErrorOf(dir / "a.txt").find("unknown annotation format"), std::string::npos);
}

TEST(AnnotationFileTest, ReadsJsonAndReportsBadElements) {
  const auto dir = testing::ScratchDir("json");
  Write(dir / "a.json",
        "{\"images\": [\n"
        "  {\"file\": \"one.png\", \"boxes\": [[1, 2, 3, 4], [5, 6, 7, 8]], \"ignore\": [[0, 0, 9, 9]]},\n"
        "  {\"file\": \"two.png\"}\n"
        "]}\n");
  const auto images = ReadAnnotationFile(dir / "a.json");
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].boxes.size(), 2u);
  EXPECT_EQ(images[0].boxes[1], cv::Rect2d(5, 6, 7, 8));
  EXPECT_EQ(images[0].ignore.size(), 1u);
  EXPECT_TRUE(images[1].boxes.empty());

  Write(dir / "bad.json",
        "{\"images\": [\n"
        "  {\"file\": \"one.png\"},\n"
        "  {\"file\": \"two.png\", \"boxes\": [[1, 2, 3]]}\n"
        "]}\n");
  const std::string e = ErrorOf(dir / "bad.json");
  EXPECT_NE(e.find("bad.json:3: images[1].boxes[0]"), std::string::npos) << e;
  Write(dir / "syntax.json", "{\"images\": [\n  {\"file\": \"one.png\",,}\n]}\n");
  EXPECT_NE(ErrorOf(dir / "syntax.json").find("syntax.json:2: JSON syntax error"), std::string::npos)
      << ErrorOf(dir / "syntax.json");
}

}  // namespace
}  // namespace lookout::datasets
