#include "apps/command.h"

#include <iostream>

#include "core/errors.h"

namespace vfsd::app {

int run_guarded(const std::string& command, const std::function<int()>& body) {
  const std::string who = "vfsd " + command + ": ";
  try {
    return body();
  } catch (const InvalidInput& e) {
    std::cerr << who << e.what() << "\n";
    return kBadInput;
  } catch (const IoError& e) {
    std::cerr << who << e.what() << "\n";
    return kBadInput;
  } catch (const CLI::Error& e) {
    std::cerr << who << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << who << e.what() << "\n";
    return kWorkFailed;
  }
}

}  // namespace vfsd::app
