// vfsd_bench's main: Google Benchmark's, after the process environment of the vfsd tool (huge pages,
// OpenBLAS without worker threads; core/process_environment.h), so the suites allocate and share the cores
// as the tool does; the context records the huge pages.
#include <benchmark/benchmark.h>

#include "core/process_environment.h"

int main(int argc, char** argv) {
  vfsd::start_with_process_environment(argv);
  benchmark::AddCustomContext("malloc_huge_pages", vfsd::huge_page_malloc_requested() ? "on" : "off");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
