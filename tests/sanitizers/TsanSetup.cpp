// Linked into the ThreadSanitizer test programs: TSan's options, its suppressions and libtbb's
// annotations (TbbTsanAnnotations.c), so that `ctest -L tsan` needs no environment. Each suppression is for
// what TSan cannot see into: Debian's libtbb is not instrumented, so the order their own
// synchronisation gives is invisible to it. Only reports whose top frame is in that library's code are left
// out; a race between two accesses of DOR's own code is still reported.
#include <cstdlib>

extern "C" const char* __tsan_default_options() {
  return "halt_on_error=1 second_deadlock_stack=1";
}

extern "C" const char* __tsan_default_suppressions() {
  return
      // TBB's task objects and wait nodes, spawned on one thread, run, stolen and freed on others,
      // and the stack memory they lived in, reused after the wait that libtbb orders.
      "race_top:tbb::detail::\n"
      // TBB's parallel sort: std::sort on the parts it hands from thread to thread.
      "race:tbb::detail::d1::quick_sort_\n"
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
