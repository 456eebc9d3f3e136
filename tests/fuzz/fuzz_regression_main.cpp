// Corpus regression runner: feeds every file of a corpus folder (or every file named on the command
// line) to a fuzz target's LLVMFuzzerTestOneInput, without libFuzzer, so the corpora and the
// reproducers of past findings run in every CI build, with gcc as well as clang. A crash or a
// sanitizer report fails the test; the file being run is printed first so the failure names it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
// Optional, as in libFuzzer.
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

// stdio, not istreambuf_iterator: gcc 12's -Wnull-dereference trips over the latter at -O2.
bool read_file(const std::filesystem::path& path, std::vector<std::uint8_t>& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  out.clear();
  std::uint8_t chunk[65536];
  std::size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) out.insert(out.end(), chunk, chunk + n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE...\n", argv[0]);
    return 2;
  }
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    std::error_code ec;
    if (std::filesystem::is_directory(arg, ec)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(arg)) {
        if (entry.is_regular_file()) inputs.push_back(entry.path());
      }
    } else if (std::filesystem::is_regular_file(arg, ec)) {
      inputs.push_back(arg);
    } else {
      std::fprintf(stderr, "%s: no such file or folder\n", argv[i]);
      return 2;
    }
  }
  // A fixed order makes a failure reproducible from the log.
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    // An empty corpus would make this test pass without testing anything.
    std::fprintf(stderr, "no corpus files found\n");
    return 2;
  }
  std::vector<std::uint8_t> bytes;
  std::size_t total_bytes = 0;
  for (const auto& path : inputs) {
    if (!read_file(path, bytes)) {
      std::fprintf(stderr, "%s: cannot read\n", path.c_str());
      return 2;
    }
    std::fprintf(stderr, "running %s (%zu bytes)\n", path.c_str(), bytes.size());
    // libFuzzer never hands a target a null pointer for an empty input; neither do we.
    const std::uint8_t dummy = 0;
    LLVMFuzzerTestOneInput(bytes.empty() ? &dummy : bytes.data(), bytes.size());
    total_bytes += bytes.size();
  }
  std::printf("%zu inputs (%zu bytes) ran without a finding\n", inputs.size(), total_bytes);
  return 0;
}
