// libFuzzer target for the scenario parser: any byte string must either parse or raise
// ScenarioError, never crash, hang, or throw anything else. Built and run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sbmpo::cli::Scenario s = sbmpo::cli::parse_scenario(text, "fuzz.yaml", "/nonexistent");
    (void)s;
  } catch (const sbmpo::cli::ScenarioError&) {
    // a clear error: the expected outcome for bad input
  } catch (...) {
    std::abort();  // any other exception escaping the parser is a bug
  }
  return 0;
}
