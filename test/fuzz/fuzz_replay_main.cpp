/*
 * Replay driver of a fuzz target when libFuzzer is not available (any compiler): runs the target on every file given
 * on the command line (e.g. a corpus or crash-* reproducers) and on a fixed set of pseudo-random inputs. Exit code 0
 * when nothing aborted; 2 when an input cannot be used (missing, not a regular file, e.g. a FIFO, a device or a
 * folder, or larger than 64 MiB): every input is checked before the first one runs, read as the programs read
 * theirs (vpReadInputBytes: never waiting on a FIFO, never reading without end).
 */
#include <visp3/common_app/vpInputFile.h>

#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
  const size_t maxBytes = 64u * 1024u * 1024u;
  std::vector<std::string> inputs; // every input read before the first one runs: a bad one stops the replay first
  for (int i = 1; i < argc; ++i) {
    try {
      inputs.push_back(vpReadInputBytes(argv[i], maxBytes)); // the exact bytes (a byte order mark too)
    } catch (const vpException &e) {
      std::fprintf(stderr, "error: %s\n", e.getStringMessage().c_str());
      return 2;
    }
  }
  for (const std::string &d : inputs)
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t *>(d.data()), d.size());
  const size_t files = inputs.size();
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
