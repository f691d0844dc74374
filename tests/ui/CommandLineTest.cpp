// dor-gui's command line: exit codes and messages that need no rendering, and the private Xvfb.
#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>

#include "TestUtil.hpp"
#include "dor/ui/PrivateDisplay.hpp"

using dor::ui::test::run;

namespace {
const std::string kExe = DOR_GUI_EXE;
}

TEST(CommandLine, BadInputExitsWithTwoAndNamesTheProblem) {
  QTemporaryDir dir;
  const std::string out = dir.filePath("out").toStdString();
  auto r = run(kExe + " --headless --a /nonexistent/a.pcd --b /nonexistent/b.pcd --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/a.pcd"), std::string::npos) << r.output;

  r = run(kExe + " --headless --size 10by10 --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;

  r = run(kExe + " --headless --no-such-option");
  EXPECT_EQ(r.code, 2) << r.output;

  r = run(kExe + " --headless");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;

  const QString corrupt = dir.filePath("corrupt.pcd");
  QFile f(corrupt);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("# .PCD v0.7\nFIELDS x y\nSIZE 4\nthis is not a point cloud\n");
  f.close();
  r = run(kExe + " --headless --a " + corrupt.toStdString() + " --b " + corrupt.toStdString() + " --out " +
          out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("corrupt.pcd"), std::string::npos) << r.output;

  const QString params = dir.filePath("params.json");
  QFile pf(params);
  ASSERT_TRUE(pf.open(QIODevice::WriteOnly));
  pf.write(R"({"cluster": {"tolerance": -1}})");
  pf.close();
  r = run(kExe + " --headless --params " + params.toStdString() + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cluster.tolerance"), std::string::npos) << r.output;
  EXPECT_FALSE(QFileInfo::exists(dir.filePath("out/report.json")));
}

TEST(CommandLine, HelpExitsWithZero) {
  const auto r = run(kExe + " --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--headless"), std::string::npos);
  EXPECT_NE(r.output.find("--kitti"), std::string::npos);
}

TEST(CommandLine, WithoutDisplayOrXvfbTheMessageNamesTheFix) {
  QTemporaryDir dir;
  // PATH without Xvfb; the demo scene loads, then rendering cannot start.
  const auto r = run("env -u DISPLAY PATH=/nonexistent " + kExe + " --headless --size 64x48 --out " +
                     dir.filePath("out").toStdString());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("xvfb"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Xvfb is not installed"), std::string::npos) << r.output;

  const auto window = run("env -u DISPLAY -u QT_QPA_PLATFORM " + kExe);
  EXPECT_EQ(window.code, 1) << window.output;
  EXPECT_NE(window.output.find("xvfb-run"), std::string::npos) << window.output;
}

TEST(CommandLine, WithoutDisplayHeadlessStartsAPrivateXvfb) {
  if (dor::ui::findOnPath("Xvfb").empty()) GTEST_SKIP() << "Xvfb is not installed";
  QTemporaryDir dir;
  const QString out = dir.filePath("out");
  const auto r = run("env -u DISPLAY " + kExe + " --headless --size 320x240 --out " + out.toStdString());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("private Xvfb"), std::string::npos) << r.output;
  for (const char* name :
       {"a.png", "b.png", "clusters.png", "removed.png", "grid.png", "report.json", "static_a.pcd"})
    EXPECT_TRUE(QFileInfo::exists(out + "/" + name)) << name;
}
