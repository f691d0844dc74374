#include "dor/ui/RecentFiles.hpp"

#include <QFileInfo>
#include <QSettings>
#include <algorithm>

namespace dor::ui {
namespace {

bool exists(const RecentFiles::Entry& entry) {
  return !entry.isEmpty() &&
         std::all_of(entry.begin(), entry.end(), [](const QString& p) { return QFileInfo::exists(p); });
}

RecentFiles::Entry absolute(const RecentFiles::Entry& entry) {
  RecentFiles::Entry out;
  for (const auto& p : entry) out << QFileInfo(p).absoluteFilePath();
  return out;
}

}  // namespace

void RecentFiles::add(const Entry& entry) {
  const Entry e = absolute(entry);
  remove(e);
  entries_.insert(entries_.begin(), e);
  if (static_cast<int>(entries_.size()) > capacity_) entries_.resize(static_cast<std::size_t>(capacity_));
}

void RecentFiles::remove(const Entry& entry) {
  const Entry e = absolute(entry);
  entries_.erase(std::remove(entries_.begin(), entries_.end(), e), entries_.end());
}

int RecentFiles::prune() {
  const auto before = entries_.size();
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](const Entry& e) { return !exists(e); }),
                 entries_.end());
  return static_cast<int>(before - entries_.size());
}

const std::vector<RecentFiles::Entry>& RecentFiles::entries() {
  prune();
  return entries_;
}

void RecentFiles::load(const QSettings& settings, const char* key) {
  entries_.clear();
  // Stored as one string per entry, paths separated by newlines (which paths do not contain).
  for (const auto& line : settings.value(key).toStringList()) {
    const Entry e = line.split('\n', Qt::SkipEmptyParts);
    if (!e.isEmpty() && static_cast<int>(entries_.size()) < capacity_) entries_.push_back(e);
  }
  prune();
}

void RecentFiles::save(QSettings& settings, const char* key) const {
  QStringList lines;
  for (const auto& e : entries_) lines << e.join('\n');
  settings.setValue(key, lines);
}

QString RecentFiles::describe(const Entry& entry) {
  // The last folders of the path tell "00/" of one dataset from another's; the menu's tooltip
  // has the whole path.
  auto tail = [](const QString& path, int parts) {
    const QStringList all = QFileInfo(path).absoluteFilePath().split('/', Qt::SkipEmptyParts);
    const QStringList kept = all.mid(std::max(0, static_cast<int>(all.size()) - parts));
    return (kept.size() < all.size() ? QString(".../") : QString("/")) + kept.join('/');
  };
  if (entry.size() == 1 && QFileInfo(entry.front()).isDir()) return tail(entry.front(), 3) + "/";
  if (entry.size() == 2 && QFileInfo(entry[0]).absolutePath() == QFileInfo(entry[1]).absolutePath())
    return tail(QFileInfo(entry[0]).absolutePath(), 2) + "/{" + QFileInfo(entry[0]).fileName() + ", " +
           QFileInfo(entry[1]).fileName() + "}";
  QStringList names;
  for (const auto& p : entry) names << tail(p, 2);
  return names.join(" + ");
}

}  // namespace dor::ui
