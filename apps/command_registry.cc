#include "apps/command_registry.h"

#include "frontend/io/input_error.h"

#include <cstdio>
#include <exception>

namespace stripeslam {

std::vector<RegisteredCommand>& CommandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

CommandRegistration::CommandRegistration(const std::string& name,
                                         CommandFactory factory) {
  CommandRegistry().push_back({name, std::move(factory)});
}

GlobalOptions* MutableGlobals() {
  static GlobalOptions globals;
  return &globals;
}
const GlobalOptions& Globals() { return *MutableGlobals(); }

int RunGuarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "stripeslam: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stripeslam: internal error: %s\n", e.what());
    return kExitInternal;
  }
}

}  // namespace stripeslam
