// A main() for the fuzz targets where libFuzzer is not used (the gcc build, and ctest): runs
// every corpus file through the target, then a number of deterministic mutations of them
// (bit flips, bytes overwritten with edge values, ranges dropped or repeated, numbers in text
// replaced by nan/inf/huge values, two inputs spliced). Not coverage-guided: that is the clang
// build (scripts/fuzz.sh). A broken contract aborts, which fails the test.
//   fuzz_X [--mutations N] [--seed S] FILE_OR_DIR...
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

using Bytes = std::vector<uint8_t>;

void collect(const std::string& path, std::vector<Bytes>& corpus) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    std::fprintf(stderr, "fuzz replay: %s does not exist\n", path.c_str());
    std::exit(2);
  }
  if (S_ISDIR(st.st_mode)) {
    DIR* dir = opendir(path.c_str());
    std::vector<std::string> names;
    while (dirent* e = readdir(dir))
      if (e->d_name[0] != '.') names.push_back(path + "/" + e->d_name);
    closedir(dir);
    std::sort(names.begin(), names.end());  // the same order, so the same mutations, each run
    for (const std::string& n : names) collect(n, corpus);
    return;
  }
  std::ifstream in(path, std::ios::binary);
  corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Bytes mutate(const std::vector<Bytes>& corpus, std::mt19937_64& rng) {
  auto pick = [&](size_t n) { return n == 0 ? size_t(0) : size_t(rng() % n); };
  Bytes b = corpus[pick(corpus.size())];
  const int edits = 1 + int(rng() % 4);
  static const char* const kNumbers[] = {"nan", "inf",  "-inf", "1e308", "-1e-320",
                                         "",    "0x10", "1 2",  "-0",    "99999999999999999999"};
  static const uint8_t kBytes[] = {0, 0xff, 0x7f, 0x80, '<', '>', '"', '/', '\n', ' '};
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 6) {
      case 0:
        if (!b.empty()) b[pick(b.size())] ^= uint8_t(1u << (rng() % 8));
        break;
      case 1:
        if (!b.empty()) b[pick(b.size())] = kBytes[pick(sizeof kBytes)];
        break;
      case 2: {  // drop a range
        if (b.empty()) break;
        const size_t at = pick(b.size()), n = 1 + pick(std::min<size_t>(b.size() - at, 64));
        b.erase(b.begin() + long(at), b.begin() + long(std::min(b.size(), at + n)));
        break;
      }
      case 3: {  // repeat a range
        if (b.empty() || b.size() > 100000) break;
        const size_t at = pick(b.size()), n = 1 + pick(std::min<size_t>(b.size() - at, 64));
        const Bytes piece(b.begin() + long(at), b.begin() + long(std::min(b.size(), at + n)));
        b.insert(b.begin() + long(pick(b.size() + 1)), piece.begin(), piece.end());
        break;
      }
      case 4: {  // a number in text becomes an edge value
        std::vector<size_t> starts;
        for (size_t i = 0; i < b.size(); ++i)
          if ((b[i] >= '0' && b[i] <= '9') && (i == 0 || !(b[i - 1] >= '0' && b[i - 1] <= '9')))
            starts.push_back(i);
        if (starts.empty()) break;
        size_t at = starts[pick(starts.size())], end = at;
        while (end < b.size() && ((b[end] >= '0' && b[end] <= '9') || b[end] == '.')) ++end;
        const std::string v = kNumbers[pick(std::size(kNumbers))];
        b.erase(b.begin() + long(at), b.begin() + long(end));
        b.insert(b.begin() + long(at), v.begin(), v.end());
        break;
      }
      default: {  // splice: the head of this input, the tail of another
        const Bytes& other = corpus[pick(corpus.size())];
        const size_t cut = pick(b.size() + 1), from = pick(other.size() + 1);
        b.resize(cut);
        b.insert(b.end(), other.begin() + long(from), other.end());
      }
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 0;
  unsigned long seed = 1;
  std::vector<Bytes> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mutations" && i + 1 < argc)
      mutations = std::atol(argv[++i]);
    else if (a == "--seed" && i + 1 < argc)
      seed = std::strtoul(argv[++i], nullptr, 10);
    else
      collect(a, corpus);
  }
  if (corpus.empty()) {
    std::fprintf(stderr, "usage: %s [--mutations N] [--seed S] FILE_OR_DIR...\n", argv[0]);
    return 2;
  }
  for (const Bytes& b : corpus) LLVMFuzzerTestOneInput(b.data(), b.size());
  std::mt19937_64 rng(seed);
  for (long i = 0; i < mutations; ++i) {
    const Bytes b = mutate(corpus, rng);
    LLVMFuzzerTestOneInput(b.data(), b.size());
  }
  std::printf("%zu corpus inputs and %ld mutations: every contract held\n", corpus.size(),
              mutations);
  return 0;
}
