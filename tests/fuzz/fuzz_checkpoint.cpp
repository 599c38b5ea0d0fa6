// live --resume's checkpoint reader (io::onboard::read_checkpoint, OUT/checkpoint.json: untrusted input)
// on arbitrary bytes. Checks: only std::runtime_error escapes, naming the file.

#include "fuzz_support.hpp"
#include "onboard_support.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  const std::string path = fuzz::write_file("checkpoint.json", data, size);
  try {
    (void)auvgrav::io::onboard::read_checkpoint(path);
  } catch (const std::runtime_error& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos,
                std::string("checkpoint: error without the file: ") + e.what());
  }
  return 0;
}
