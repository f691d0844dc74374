// ThreadSanitizer sees no ordering inside Debian's uninstrumented libtbb: the work a parallel_for
// did on other threads, read after it returned, looks like a data race. libtbb reports its
// synchronisation to an Intel ITT "collector" named by INTEL_LIBITTNOTIFY64 (with
// INTEL_ITTNOTIFY_GROUPS=sync); this one passes each report on to ThreadSanitizer. The code built
// with DOR_SANITIZE=thread defines TBB_USE_PROFILING_TOOLS=2, so that TBB's headers report their
// waits as well.
void __tsan_acquire(void* addr);
void __tsan_release(void* addr);

int __itt_api_version(void) {
  return 1;
}
void __itt_sync_acquired(void* addr) {
  __tsan_acquire(addr);
}
void __itt_sync_releasing(void* addr) {
  __tsan_release(addr);
}
