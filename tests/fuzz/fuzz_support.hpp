#pragma once
// Shared by the libFuzzer harnesses of tests/fuzz (README "Tests", "Fuzzing"). Each harness is
// `extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t)`; it feeds the bytes to one reader and
// checks what the reader promises: only its documented exceptions, messages that name the file, values
// in their domain, and (the differential harnesses) the same result as the slow path. A broken promise
// calls fuzz::fail, which aborts: libFuzzer reports it as a crash and saves the input.
// Built with -DAUVGRAV_FUZZ=ON (clang, -fsanitize=fuzzer); without it, replay_main.cpp links the same
// harness into a program that runs it over the seed corpus (the `fuzz` ctest label of the normal build).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "\nFUZZ CHECK FAILED: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void check(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// With AUVGRAV_FUZZ_VERBOSE set: prints why an input was refused (to check that seeds are accepted).
inline void note(const std::string& what) {
  if (std::getenv("AUVGRAV_FUZZ_VERBOSE")) std::fprintf(stderr, "refused: %s\n", what.c_str());
}

inline bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.substr(0, prefix.size()) == prefix;
}

/// A private scratch folder for this process (removed at exit), for readers that take a path.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("auvgrav-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                      ("auvgrav-fuzz-" + std::to_string(::getpid())),
                                  ec);
    });
    return d;
  }();
  return dir;
}

/// Writes the bytes to scratch_dir()/name and returns the path.
inline std::string write_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) fail("cannot write the scratch file " + path);
  return path;
}

}  // namespace fuzz
