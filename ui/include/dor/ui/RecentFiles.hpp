#pragma once

#include <QString>
#include <QStringList>
#include <vector>

class QSettings;

namespace dor::ui {

// Recently opened inputs, newest first. An entry is one path (a sequence folder, a parameter
// file) or two (a frame pair). Entries whose files have gone are pruned when listed or loaded.
class RecentFiles {
 public:
  using Entry = QStringList;
  explicit RecentFiles(int capacity = 10) : capacity_(capacity) {}

  void add(const Entry& entry);
  void remove(const Entry& entry);
  // Drops entries with a missing path; returns how many went.
  int prune();
  const std::vector<Entry>& entries();
  void clear() { entries_.clear(); }

  void load(const QSettings& settings, const char* key);
  void save(QSettings& settings, const char* key) const;

  static QString describe(const Entry& entry);

 private:
  int capacity_;
  std::vector<Entry> entries_;
};

}  // namespace dor::ui
