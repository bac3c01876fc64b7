// libFuzzer target: vfsd::parse_scenario on arbitrary text, plus the scenario_to_json round trip
// (fuzz_contracts.h).
#include "fuzz_contracts.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vfsd::fuzz::scenario_contract(data, size);
  return 0;
}
