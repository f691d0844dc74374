// Linked into the ThreadSanitizer test programs: TSan's options, its suppressions and libtbb's
// annotations (TbbTsanAnnotations.c), so that `ctest -L tsan` needs no environment. Each suppression is for
// what TSan cannot see into: Debian's libtbb and Qt Core are not instrumented, so the order their own
// synchronisation gives is invisible to it. Only reports about those libraries' own accesses are left
// out; a race between two accesses of DOR's own code is still reported.
#include <cstdlib>

extern "C" const char* __tsan_default_options() {
  return "halt_on_error=1 second_deadlock_stack=1";
}

extern "C" const char* __tsan_default_suppressions() {
  // The build keeps line tables, so that inlined frames are reported as themselves: a template
  // of TBB's headers is named by its file, and DOR's code inlined into it stays DOR's own frame.
  return
      // TBB's task objects, ranges and wait nodes, spawned on one thread, run, stolen and freed
      // on others: a report whose innermost frame is in TBB's headers or library is about them.
      "race_top:tbb::detail::\n"
      "race_top:/oneapi/tbb/\n"
      // A wait's completion count (wait_context), counted down by the thread that ran the last task
      // while it lives on the waiting thread's stack, which is reused after the wait returns.
      "race:/oneapi/tbb/detail/_task.h\n"
      // A parallel_for's ranges, copied (memcpy, so the innermost frame is TSan's own) out of
      // the partitioner's range_vector of a task that one thread ran and TBB's pool then handed,
      // freed, to another for a new task. range_vector's code runs no code of DOR's: a report
      // with it in a stack is about TBB's memory.
      "race:range_vector\n"
      // TBB's parallel sort: std::sort on the parts it hands from thread to thread.
      "race:tbb::detail::d1::quick_sort_\n"
      // Qt Core is not instrumented either, and its QMutex waits on a futex, unseen: what its own
      // code copies and frees (a queued signal's arguments, the thread's list of posted events,
      // appended to by the runner's worker and compacted by the GUI thread) is ordered by it. The
      // accesses of Qt's calls into the C library are left out; DOR's own code is still checked.
      "called_from_lib:libQt5Core.so\n"
      // PCL's io pulls in OpenNI2, whose library constructor unlocks a mutex it never locked.
      "mutex:libOpenNI2.so\n";
}

namespace {
// Read by libtbb when it first starts its threads, after the program's static initialisation.
const bool annotated = [] {
  setenv("INTEL_LIBITTNOTIFY64", DOR_TBB_TSAN_COLLECTOR, 0);
  setenv("INTEL_ITTNOTIFY_GROUPS", "sync", 0);
  return true;
}();
}  // namespace
