#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QSettings>
#include <QTemporaryDir>

#include "dor/ui/RecentFiles.hpp"

using dor::ui::RecentFiles;

namespace {
QString touch(const QTemporaryDir& dir, const QString& name) {
  const QString path = dir.filePath(name);
  QFile f(path);
  f.open(QIODevice::WriteOnly);
  f.write("x");
  return path;
}
}  // namespace

TEST(RecentFiles, NewestFirstWithoutDuplicatesAndCapped) {
  QTemporaryDir dir;
  RecentFiles recent(3);
  const QString a = touch(dir, "a.bin"), b = touch(dir, "b.bin"), c = touch(dir, "c.bin"),
                d = touch(dir, "d.bin");
  recent.add({a, b});
  recent.add({c});
  recent.add({a, b});
  ASSERT_EQ(recent.entries().size(), 2u);
  EXPECT_EQ(recent.entries()[0], (QStringList{a, b}));
  recent.add({d});
  recent.add({dir.path()});
  EXPECT_EQ(recent.entries().size(), 3u);
  EXPECT_EQ(recent.entries()[0], QStringList{dir.path()});
}

TEST(RecentFiles, DescriptionsShowTheEndOfThePath) {
  QTemporaryDir dir;
  ASSERT_TRUE(QDir(dir.path()).mkpath("kitti/sequences/00/velodyne"));
  const QString seq = dir.filePath("kitti/sequences/00");
  // A sequence folder: "00/" alone says nothing; its parents tell datasets apart.
  EXPECT_EQ(RecentFiles::describe({seq}), ".../kitti/sequences/00/");
  const QString a = touch(dir, "kitti/sequences/00/velodyne/000000.bin");
  const QString b = touch(dir, "kitti/sequences/00/velodyne/000001.bin");
  EXPECT_EQ(RecentFiles::describe({a, b}), ".../00/velodyne/{000000.bin, 000001.bin}");
}

TEST(RecentFiles, PrunesEntriesWhoseFilesAreGone) {
  QTemporaryDir dir;
  RecentFiles recent;
  const QString a = touch(dir, "a.pcd"), b = touch(dir, "b.pcd");
  recent.add({a, b});
  recent.add({a});
  QFile::remove(b);
  EXPECT_EQ(recent.prune(), 1);
  ASSERT_EQ(recent.entries().size(), 1u);
  EXPECT_EQ(recent.entries()[0], QStringList{a});
}

TEST(RecentFiles, SurvivesSettingsRoundTripAndPrunesOnLoad) {
  QTemporaryDir dir;
  const QString ini = dir.filePath("settings.ini");
  const QString a = touch(dir, "a.bin"), b = touch(dir, "b.bin"), gone = touch(dir, "gone.bin");
  {
    RecentFiles recent;
    recent.add({a, b});
    recent.add({gone});
    QSettings s(ini, QSettings::IniFormat);
    recent.save(s, "files/recent");
  }
  QFile::remove(gone);
  QSettings s(ini, QSettings::IniFormat);
  RecentFiles loaded;
  loaded.load(s, "files/recent");
  ASSERT_EQ(loaded.entries().size(), 1u);
  EXPECT_EQ(loaded.entries()[0], (QStringList{a, b}));
}
