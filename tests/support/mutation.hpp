// tests/support/mutation.hpp — seeded mutations of shipped input files, and a
// harness that feeds them to a reader and sorts every outcome.
//
// A reader passes when every mutated input ends in a result or a clean refusal:
// an InputError whose message names the file. Anything else — another exception
// type, an InputError that does not say which file, a crash — is a failure.
// Every case is made from (seed, case index) alone, so one failing case is
// rerun by its index; its bytes are also written beside the scratch folder.
//
// Adding a reader is one entry: a ReaderCase with the shipped file to mutate
// and a function that reads bytes as that reader does (see
// tests/reader_mutation_test.cpp).
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "files.hpp"

#include "swelldem/error.hpp"

namespace swelldem::test {

// One random edit of `s`: a bit flip, a random byte, a truncation, a deleted
// range, or an inserted NUL, CR, LF, quote, separator, number fragment, UTF-8
// character or latin-1 byte. Positions favour the first 256 bytes, where the
// names and units rows are.
inline void mutate_once(std::string& s, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  const std::size_t pos = pick(4) == 0 ? pick(s.size() + 1) : pick(std::min<std::size_t>(s.size(), 256) + 1);
  static const char* const kUtf8[] = {"\xC2\xB5", "\xCE\x94", "\xE2\x82\xAC", "\xF0\x9F\x98\x80", "\xEF\xBB\xBF"};
  static const char kLatin1[] = {'\xE9', '\xB5', '\xFC', '\xA0', '\xFF'};
  static const char* const kText[] = {",", ";", "\t", "\n", "\r\n", "-", "e", ".", "9", "nan", "inf", "1e999",
                                      "(", ")", "[", "]", "_", " ", "file", "x"};
  switch (pick(12)) {
    case 0:
      if (pos < s.size()) s[pos] = static_cast<char>(s[pos] ^ (1 << pick(8)));
      break;
    case 1:
      if (pos < s.size()) s[pos] = static_cast<char>(pick(256));
      break;
    case 2: s.resize(pos); break;
    case 3: s.erase(pos, 1 + pick(16)); break;
    case 4: s.insert(pos, 1, '\0'); break;
    case 5: s.insert(pos, 1, '\r'); break;
    case 6: s.insert(pos, 1, '"'); break;
    case 7: s.insert(pos, kUtf8[pick(std::size(kUtf8))]); break;
    case 8: s.insert(pos, 1, kLatin1[pick(std::size(kLatin1))]); break;
    default: s.insert(pos, kText[pick(std::size(kText))]); break;
  }
}

// 1 to 3 edits of `seed`, decided by (run seed, case index) alone.
inline std::string mutated(const std::string& seed, std::uint64_t run_seed, std::size_t index) {
  std::mt19937_64 rng(run_seed * 0x9E3779B97F4A7C15ull + index);
  std::string s = seed;
  const std::size_t edits = 1 + rng() % 3;
  for (std::size_t k = 0; k < edits; ++k) mutate_once(s, rng);
  return s;
}

struct ReaderCase {
  std::string name;                 // for messages: "compression CSV (long)"
  std::filesystem::path seed;       // the shipped file to mutate
  std::size_t cases = 1000;
  // Reads `bytes` as the reader reads a file named `file`; returns normally
  // (a result) or throws (a refusal when it is an InputError naming `file`).
  std::function<void(const std::string& bytes, const std::string& file)> read;
  std::string file;                 // the name `read` gets (default: the seed's path)
};

struct Tally {
  std::size_t accepted = 0, refused = 0;
  std::vector<std::string> failures;  // "case 17: ..."
};

// Runs r.cases mutated copies of r.seed through r.read. Failing inputs are
// written to `keep` as <name>_<index>.bin.
inline Tally run_mutations(const ReaderCase& r, std::uint64_t run_seed, const std::filesystem::path& keep) {
  const std::string seed = read_file(r.seed);
  const std::string file = r.file.empty() ? r.seed.string() : r.file;
  Tally t;
  for (std::size_t i = 0; i < r.cases; ++i) {
    const std::string bytes = mutated(seed, run_seed, i);
    std::string failure;
    try {
      r.read(bytes, file);
      ++t.accepted;
    } catch (const InputError& e) {
      if (std::string(e.what()).find(file) == std::string::npos)
        failure = "InputError without the file name: " + std::string(e.what());
      else
        ++t.refused;
    } catch (const std::exception& e) {
      failure = std::string("raw exception: ") + e.what();
    } catch (...) {
      failure = "unknown exception";
    }
    if (failure.empty()) continue;
    std::string stem = r.name;
    for (char& c : stem)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    std::ofstream(keep / (stem + "_" + std::to_string(i) + ".bin"), std::ios::binary) << bytes;
    t.failures.push_back(r.name + " case " + std::to_string(i) + ": " + failure);
  }
  return t;
}

}  // namespace swelldem::test
