#include "core/support/source.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace acumen;

TEST(SourceFile, LineColIsOneBased) {
  SourceFile f("a.acm", "ab\ncd\n");
  EXPECT_EQ(f.lineCol(0).line, 1u);
  EXPECT_EQ(f.lineCol(0).column, 1u);
  EXPECT_EQ(f.lineCol(1).column, 2u);
  EXPECT_EQ(f.lineCol(3).line, 2u);
  EXPECT_EQ(f.lineCol(3).column, 1u);
  EXPECT_EQ(f.lineCol(4).column, 2u);
  EXPECT_EQ(f.lineCount(), 3u);  // the empty line after the last newline
}

TEST(SourceFile, ColumnsCountCodePointsNotBytes) {
  // "é" is two bytes, "€" three: the x after them is the third character.
  SourceFile f("u.acm",
               "\xC3\xA9\xE2\x82\xAC"
               "x");
  EXPECT_EQ(f.lineCol(5).column, 3u);
}

TEST(SourceFile, LineTextStripsTerminators) {
  SourceFile f("a.acm", "one\r\ntwo\rthree\nfour");
  EXPECT_EQ(f.lineCount(), 4u);
  EXPECT_EQ(f.lineText(1), "one");
  EXPECT_EQ(f.lineText(2), "two");
  EXPECT_EQ(f.lineText(3), "three");
  EXPECT_EQ(f.lineText(4), "four");
  EXPECT_EQ(f.lineText(5), "");
  EXPECT_EQ(f.lineStart(2), 5u);
  EXPECT_EQ(f.lineCol(5).line, 2u);
}

TEST(SourceFile, SliceClampsToText) {
  SourceFile f("a.acm", "hello");
  EXPECT_EQ(f.slice({1, 3}), "el");
  EXPECT_EQ(f.slice({3, 100}), "lo");
  EXPECT_EQ(f.slice({100, 200}), "");
}

TEST(SourceFile, EmptyFile) {
  SourceFile f("e.acm", "");
  EXPECT_EQ(f.lineCount(), 1u);
  EXPECT_EQ(f.lineCol(0).line, 1u);
  EXPECT_EQ(f.lineCol(0).column, 1u);
  EXPECT_EQ(f.lineText(1), "");
}

TEST(SourceFile, LoadReadsBytesAndReportsMissingFile) {
  std::string path = std::string(ACUMEN_BINARY_DIR) + "/source_test_tmp.acm";
  {
    std::ofstream o(path, std::ios::binary);
    o << std::string("x\0y\0z", 5);
  }
  SourceFile f;
  std::string err;
  ASSERT_TRUE(SourceFile::load(path, f, &err));
  EXPECT_EQ(f.text().size(), 5u);
  EXPECT_EQ(f.name(), path);
  std::remove(path.c_str());
  EXPECT_FALSE(SourceFile::load(path + ".missing", f, &err));
  EXPECT_NE(err.find("cannot open"), std::string::npos);
}

// Robustness findings (issue 17): every path that is not a readable model file gets the
// reason, and devices, FIFOs, directories and oversized files are refused before reading.
TEST(SourceFile, LoadNamesTheReason) {
  SourceFile f;
  std::string err;
  SourceFile::Failure why;
  EXPECT_FALSE(SourceFile::load("/nonexistent/x.acm", f, &err, SourceFile::kMaxFileBytes, &why));
  EXPECT_NE(err.find("no such file or directory"), std::string::npos) << err;
  EXPECT_EQ(why, SourceFile::Failure::CannotOpen);

  std::string dir = std::string(ACUMEN_BINARY_DIR) + "/source_test_dir";
  std::filesystem::create_directories(dir);
  EXPECT_FALSE(SourceFile::load(dir, f, &err, SourceFile::kMaxFileBytes, &why));
  EXPECT_NE(err.find("is a directory"), std::string::npos) << err;

  std::string loop = std::string(ACUMEN_BINARY_DIR) + "/source_test_loop.acm";
  std::filesystem::remove(loop);
  std::filesystem::create_symlink(loop, loop);
  EXPECT_FALSE(SourceFile::load(loop, f, &err, SourceFile::kMaxFileBytes, &why));
  EXPECT_NE(err.find("too many levels of symbolic links"), std::string::npos) << err;
  std::filesystem::remove(loop);
}

TEST(SourceFile, LoadRefusesDevicesAndFifosBeforeReading) {
  SourceFile f;
  std::string err;
  SourceFile::Failure why;
  for (const char* dev : {"/dev/zero", "/dev/urandom"}) {
    EXPECT_FALSE(SourceFile::load(dev, f, &err, SourceFile::kMaxFileBytes, &why));
    EXPECT_EQ(why, SourceFile::Failure::Refused);
    EXPECT_NE(err.find("a character device"), std::string::npos) << err;
  }
  // A FIFO without a writer: opening must not block.
  std::string fifo = std::string(ACUMEN_BINARY_DIR) + "/source_test_fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_FALSE(SourceFile::load(fifo, f, &err, SourceFile::kMaxFileBytes, &why));
  EXPECT_NE(err.find("a pipe"), std::string::npos) << err;
  std::filesystem::remove(fifo);
}

TEST(SourceFile, LoadRefusesFilesAboveTheLimit) {
  std::string path = std::string(ACUMEN_BINARY_DIR) + "/source_test_big.acm";
  std::ofstream(path, std::ios::binary) << std::string(2000, 'x');
  SourceFile f;
  std::string err;
  SourceFile::Failure why;
  EXPECT_TRUE(SourceFile::load(path, f, &err, 2000, &why));
  EXPECT_EQ(f.text().size(), 2000u);
  EXPECT_FALSE(SourceFile::load(path, f, &err, 1999, &why));
  EXPECT_EQ(why, SourceFile::Failure::Refused);
  EXPECT_NE(err.find("the limit of a model file"), std::string::npos) << err;
  std::remove(path.c_str());
}
