/*
 * Replay driver for fuzz_feature_task.cpp when libFuzzer is not available (any compiler): runs the target on every
 * file given on the command line (e.g. a corpus or crash-* reproducers) and on a fixed set of pseudo-random inputs.
 * Exit code 0 when nothing aborted.
 */
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
  size_t files = 0;
  for (int i = 1; i < argc; ++i) {
    std::ifstream f(argv[i], std::ios::binary);
    if (!f) {
      std::fprintf(stderr, "cannot read %s\n", argv[i]);
      return 2;
    }
    const std::vector<char> d((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t *>(d.data()), d.size());
    ++files;
  }
  std::mt19937 rng(12345u);
  const int randomInputs = 300;
  for (int k = 0; k < randomInputs; ++k) {
    std::vector<uint8_t> d(rng() % 512);
    for (uint8_t &c : d)
      c = static_cast<uint8_t>(rng());
    LLVMFuzzerTestOneInput(d.data(), d.size());
  }
  std::printf("replayed %zu files and %d pseudo-random inputs without a finding\n", files, randomInputs);
  return 0;
}
