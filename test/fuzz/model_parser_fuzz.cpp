// libFuzzer target: the model reader on arbitrary bytes. Its contract: it returns a Model or
// throws InvalidInput whose every diagnostic names the file and says what is wrong; any other
// exception, a crash, a leak or undefined behaviour is a bug (the sanitizers report those).
// Built by test/fuzz/run.sh (clang, libFuzzer); replayed on test/fuzz/regressions/model_parser
// and the data/ models by the ctest fuzz_regression.model_parser.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sbrm::Model m = sbrm::parse_model(text, "fuzz.yaml");
    if (m.curves.empty() || m.patches.empty()) {
      std::fprintf(stderr, "a model without curves or patches was accepted\n");
      std::abort();
    }
  } catch (const sbrm::InvalidInput& e) {
    if (e.diagnostics().empty()) {
      std::fprintf(stderr, "InvalidInput without a diagnostic: %s\n", e.what());
      std::abort();
    }
    for (const auto& d : e.diagnostics())
      if (d.message.empty() || d.where.file != "fuzz.yaml") {
        std::fprintf(stderr, "a diagnostic without a message or the file name: %s\n", d.str().c_str());
        std::abort();
      }
  }
  return 0;
}
