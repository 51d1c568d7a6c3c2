// Replays fuzz inputs through a libFuzzer target without libFuzzer (any compiler): every file
// under the folders and files on the command line is one input. The regression test of each
// crash the fuzzers found (test/fuzz/regressions/TARGET/), and of the seed inputs. With
// `--random N SEED`, also N inputs of random bytes (8 to 512, a fixed generator): a deterministic
// slice of what the fuzzer explores, where a target with an oracle (plc_check) checks it on each.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  size_t random = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--random" && i + 2 < argc) {
      random = std::stoul(argv[i + 1]);
      std::mt19937_64 gen(std::stoull(argv[i + 2]));
      std::uniform_int_distribution<int> len(8, 512), byte(0, 255);
      std::vector<std::uint8_t> bytes;
      for (size_t k = 0; k < random; ++k) {
        bytes.resize(static_cast<size_t>(len(gen)));
        for (auto& b : bytes) b = static_cast<std::uint8_t>(byte(gen));
        LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      }
      i += 2;
      continue;
    }
    if (fs::is_directory(argv[i])) {
      for (const auto& e : fs::recursive_directory_iterator(argv[i]))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(argv[i])) {
      files.push_back(argv[i]);
    } else {
      std::fprintf(stderr, "no such file or folder: %s\n", argv[i]);
      return 2;
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replayed %zu inputs and %zu random ones\n", files.size(), random);
  return files.empty() && random == 0 ? 2 : 0;
}
