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

// A PASCAL v1 file as Penn-Fudan writes them: image name relative to the data set's root,
// boxes counted from (1, 1).
std::string Pascal(const std::string& image, const std::string& boxes) {
  return "# Compatible with PASCAL Annotation Version 1.00\nImage filename : \"" + image +
         "\"\n# Top left pixel co-ordinates : (1, 1)\n" + boxes;
}
const char* kBox1 =
    "Bounding box for object 1 \"PASpersonWalking\" (Xmin, Ymin) - (Xmax, Ymax) : (11, 21) - (40, 80)\n";
const char* kBox2 =
    "Bounding box for object 2 \"PASpersonWalking\" (Xmin, Ymin) - (Xmax, Ymax) : (101, 1) - (150, 100)\n";

TEST(AnnotationFileTest, ReadsAPascalListRelativeToItsFolderAndGivesTheSameAsTheCsv) {
  const auto dir = testing::ScratchDir("pascal_list");
  std::filesystem::create_directories(dir / "Set/Annotation");
  Write(dir / "Set/Annotation/a.txt", Pascal("Set/Images/a.png", std::string(kBox1) + kBox2));
  Write(dir / "Set/Annotation/b.txt", Pascal("Set/Images/b.png", ""));
  Write(dir / "annotations.lst", "# the list\nSet/Annotation/a.txt\n\nSet/Annotation/b.txt\n");
  const auto images = ReadAnnotationFile(dir / "annotations.lst");
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].path, dir / "Set/Images/a.png");
  ASSERT_EQ(images[0].boxes.size(), 2u);
  EXPECT_EQ(images[0].boxes[0], cv::Rect2d(10, 20, 30, 60));
  EXPECT_EQ(images[0].boxes[1], cv::Rect2d(100, 0, 50, 100));
  EXPECT_TRUE(images[0].ignore.empty());
  EXPECT_EQ(images[1].path, dir / "Set/Images/b.png");
  EXPECT_TRUE(images[1].boxes.empty());
  // The same ground truth written as this project's CSV (0-based x, y, width, height).
  Write(dir / "same.csv",
        "image,x,y,width,height,label\n"
        "Set/Images/a.png,10,20,30,60,person\n"
        "Set/Images/a.png,100,0,50,100,person\n"
        "Set/Images/b.png,,,,,\n");
  const auto csv = ReadAnnotationFile(dir / "same.csv");
  ASSERT_EQ(csv.size(), images.size());
  for (size_t i = 0; i < csv.size(); ++i) {
    EXPECT_EQ(csv[i].path, images[i].path);
    EXPECT_EQ(csv[i].boxes, images[i].boxes);
  }
  // --image-root replaces the list's folder.
  EXPECT_EQ(ReadAnnotationFile(dir / "annotations.lst", "/data")[0].path, "/data/Set/Images/a.png");
}

TEST(AnnotationFileTest, ReadsAFolderOfPascalFilesInNameOrder) {
  const auto dir = testing::ScratchDir("pascal_folder");
  Write(dir / "z.txt", Pascal("z.png", kBox1));
  Write(dir / "a.txt", Pascal("a.png", ""));
  Write(dir / "notes.md", "not an annotation");
  const auto images = ReadAnnotationFile(dir);
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].path, dir / "a.png");
  EXPECT_EQ(images[1].path, dir / "z.png");
  EXPECT_EQ(images[1].boxes.at(0), cv::Rect2d(10, 20, 30, 60));
  const auto empty = testing::ScratchDir("pascal_empty");
  EXPECT_NE(ErrorOf(empty).find("no PASCAL v1 .txt annotation files"), std::string::npos);
}

TEST(AnnotationFileTest, BadPascalListEntriesNameTheFileAndLine) {
  const auto dir = testing::ScratchDir("pascal_bad");
  Write(dir / "noimage.txt", std::string(kBox1));
  Write(dir / "badbox.txt", Pascal("x.png", "Bounding box for object 1 \"P\" (Xmin, Ymin) - (Xmax, Ymax) : (1, 2) - (3)\n"));
  Write(dir / "a.lst", "noimage.txt\n");
  EXPECT_NE(ErrorOf(dir / "a.lst").find("no 'Image filename' line (listed at " + (dir / "a.lst").string() + ":1)"),
            std::string::npos) << ErrorOf(dir / "a.lst");
  Write(dir / "b.lst", "badbox.txt\n");
  EXPECT_NE(ErrorOf(dir / "b.lst").find((dir / "badbox.txt").string() + ":4:"), std::string::npos)
      << ErrorOf(dir / "b.lst");
  Write(dir / "c.lst", "absent.txt\n");
  EXPECT_NE(ErrorOf(dir / "c.lst").find("absent.txt"), std::string::npos);
  EXPECT_NE(ErrorOf(dir / "a.xml").find("unknown annotation format"), std::string::npos);
}

}  // namespace
}  // namespace lookout::datasets
