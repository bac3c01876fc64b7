// libFuzzer target: vfsd::sweep::parse_experiment (the experiment file of issue 6) on arbitrary
// text (fuzz_contracts.h). Built only when src/sweep exists.
#include "fuzz_contracts.h"

#ifndef VFSD_FUZZ_HAVE_EXPERIMENTS
#error "fuzz_experiment needs src/sweep/experiment_spec.h"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vfsd::fuzz::experiment_contract(data, size);
  return 0;
}
