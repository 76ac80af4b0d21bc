#include "datasets/inria_dataset.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

void Write(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

const char* kAnnotation =
    "# PASCAL Annotation Version 1.00\n"
    "\n"
    "Image filename : \"Train/pos/crop_000010.png\"\n"
    "Image size (X x Y x C) : 594 x 720 x 3\n"
    "Database : \"The INRIA Rouen Database\"\n"
    "Objects with ground truth : 2 { \"PASpersonWalking\" \"PASpersonWalking\" }\n"
    "# Top left pixel co-ordinates : (0, 0)\n"
    "# Details for pedestrian 1 (\"PASpersonWalking\")\n"
    "Original label for object 1 \"PASpersonWalking\" : \"UprightPerson\"\n"
    "Center point on object 1 \"PASpersonWalking\" (X, Y) : (341, 216)\n"
    "Bounding box for object 1 \"PASpersonWalking\" (Xmin, Ymin) - (Xmax, Ymax) : (261, 109) - (511, 705)\n"
    "\n"
    "Bounding box for object 2 \"PASpersonWalking\" (Xmin, Ymin) - (Xmax, Ymax) : (10, 20) - (49, 119)\r\n";

TEST(InriaDatasetTest, ReadsPascalV1Annotation) {
  const auto dir = testing::ScratchDir("pascal");
  Write(dir / "a.txt", kAnnotation);
  const PascalAnnotation a = ReadPascalAnnotation(dir / "a.txt");
  EXPECT_EQ(a.image_filename, "Train/pos/crop_000010.png");
  EXPECT_EQ(a.image_size, cv::Size(594, 720));
  ASSERT_EQ(a.boxes.size(), 2u);
  // Inclusive pixel ranges: 261..511 is 251 pixels wide.
  EXPECT_EQ(a.boxes[0], cv::Rect2d(261, 109, 251, 597));
  EXPECT_EQ(a.boxes[1], cv::Rect2d(10, 20, 40, 100));
}

// The box convention: boxes come out 0-based (x, y of the top-left pixel), whatever origin
// the file declares. Penn-Fudan's files count from (1, 1), INRIA's (above) from (0, 0).
TEST(InriaDatasetTest, BoxesAreConvertedFromTheFilesDeclaredOrigin) {
  const auto dir = testing::ScratchDir("origin");
  Write(dir / "fudan.txt",
        "# Compatible with PASCAL Annotation Version 1.00\n"
        "Image filename : \"PennFudanPed/JPEGImages/FudanPed00001.jpg\"\n"
        "# Top left pixel co-ordinates : (1, 1)\n"
        "Bounding box for object 1 \"PASpersonWalking\" (Xmin, Ymin) - (Xmax, Ymax) : (160, 182) - (302, 431)\n");
  const PascalAnnotation a = ReadPascalAnnotation(dir / "fudan.txt");
  EXPECT_EQ(a.origin, cv::Point(1, 1));
  ASSERT_EQ(a.boxes.size(), 1u);
  EXPECT_EQ(a.boxes[0], cv::Rect2d(159, 181, 143, 250));
  // Declared after the box, and without the comment at all.
  Write(dir / "late.txt",
        "Bounding box for object 1 \"P\" (Xmin, Ymin) - (Xmax, Ymax) : (1, 1) - (10, 20)\n"
        "# Top left pixel co-ordinates : (1, 1)\n");
  EXPECT_EQ(ReadPascalAnnotation(dir / "late.txt").boxes.at(0), cv::Rect2d(0, 0, 10, 20));
  Write(dir / "none.txt",
        "Bounding box for object 1 \"P\" (Xmin, Ymin) - (Xmax, Ymax) : (1, 1) - (10, 20)\n");
  EXPECT_EQ(ReadPascalAnnotation(dir / "none.txt").boxes.at(0), cv::Rect2d(1, 1, 10, 20));
  Write(dir / "bad_origin.txt", "# Top left pixel co-ordinates : (one, 1)\n");
  EXPECT_THROW(ReadPascalAnnotation(dir / "bad_origin.txt"), std::runtime_error);
}

TEST(InriaDatasetTest, MalformedBoxLineNamesFileAndLine) {
  const auto dir = testing::ScratchDir("bad");
  Write(dir / "bad.txt",
        "Image filename : \"x.png\"\n"
        "Bounding box for object 1 \"PASperson\" (Xmin, Ymin) - (Xmax, Ymax) : (1, 2) - (3)\n");
  try {
    ReadPascalAnnotation(dir / "bad.txt");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "bad.txt").string() + ":2:"), std::string::npos)
        << e.what();
  }
  Write(dir / "flip.txt",
        "Bounding box for object 1 \"PASperson\" (Xmin, Ymin) - (Xmax, Ymax) : (9, 2) - (3, 4)\n");
  EXPECT_THROW(ReadPascalAnnotation(dir / "flip.txt"), std::runtime_error);
  EXPECT_THROW(ReadPascalAnnotation(dir / "absent.txt"), std::runtime_error);
}

TEST(InriaDatasetTest, ReadsSplitWithPositivesNegativesAndReportsMissingAnnotation) {
  const auto root = testing::ScratchDir("inria");
  Write(root / "Test/pos.lst", "Test/pos/crop_000010.png\nTest/pos/crop_000011.png\n");
  Write(root / "Test/neg.lst", "Test/neg/00001.png\n\nTest/neg/00002.png\n");
  Write(root / "Test/annotations/crop_000010.txt", kAnnotation);
  std::vector<std::string> problems;
  const auto images = ReadInriaImages(root, "Test", &problems);
  ASSERT_EQ(images.size(), 3u);  // one positive (the other has no annotation), two negatives
  EXPECT_EQ(images[0].path, root / "Test/pos/crop_000010.png");
  EXPECT_EQ(images[0].boxes.size(), 2u);
  EXPECT_TRUE(images[1].boxes.empty());
  EXPECT_EQ(images[2].path, root / "Test/neg/00002.png");
  EXPECT_NE(images[2].source.find("neg.lst:3"), std::string::npos);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("crop_000011"), std::string::npos);
}

TEST(InriaDatasetTest, ListsCropsOfBothSplits) {
  const auto root = testing::ScratchDir("crops");
  Write(root / "96X160H96/Train/pos/b.png", "");
  Write(root / "96X160H96/Train/pos/a.png", "");
  Write(root / "96X160H96/Train/pos/notes.txt", "");
  Write(root / "70X134H96/Test/pos/c.png", "");
  const auto train = ListInriaCrops(root, "Train");
  ASSERT_EQ(train.size(), 2u);
  EXPECT_EQ(train[0].path.filename(), "a.png");
  EXPECT_EQ(train[1].line, 2);
  EXPECT_EQ(ListInriaCrops(root, "Test").size(), 1u);
  EXPECT_THROW(ListInriaCrops(root / "nowhere", "Test"), std::runtime_error);
}

}  // namespace
}  // namespace lookout::datasets
