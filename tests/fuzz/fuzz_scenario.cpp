// libFuzzer target for the scenario reader (sbmpo/io/scenario_yaml.hpp): any byte string must
// either parse or raise io::ScenarioError, never crash, hang, or throw anything else; and the
// sanitisers of text.hpp must turn any bytes into terminal-safe, valid UTF-8 text. Built and run
// by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/io/text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sbmpo::io::LoadedScenario s = sbmpo::io::parse_scenario(text, "fuzz.yaml", "/nonexistent");
    (void)s;
  } catch (const sbmpo::io::ScenarioError& e) {
    // a clear error: the expected outcome for bad input; its line must be printable
    const std::string line = sbmpo::io::terminal_safe(e.what());
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) std::abort();
  } catch (...) {
    std::abort();  // any other exception escaping the reader is a bug
  }
  const std::string safe = sbmpo::io::terminal_safe(text);
  if (sbmpo::io::valid_utf8(safe) != safe) std::abort();  // terminal-safe text is valid UTF-8
  return 0;
}
