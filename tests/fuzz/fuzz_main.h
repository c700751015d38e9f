#pragma once
// The libFuzzer entry point every fuzz_<target>.cpp defines with POSEMLS_FUZZ_TARGET:
// a rejected input (posemls::Error) is fine; any other exception is a finding, reported
// and turned into a crash so that libFuzzer keeps the input.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <system_error>

#include "fuzz_loaders.h"

namespace posemls::fuzz {

inline int fuzzOne(const char* target, const std::uint8_t* data, std::size_t size) {
  static const InputFolder files = [] {
    InputFolder folder = InputFolder::forProcess();
    static const std::filesystem::path remove = folder.folder();
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(remove, ignored);
    });
    return folder;
  }();
  try {
    runTarget(files, target, std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const posemls::Error&) {
    // Rejected with a message: the loader working as it should.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_%s: unexpected exception: %s\n", target, e.what());
    std::abort();
  }
  return 0;
}

}  // namespace posemls::fuzz

#define POSEMLS_FUZZ_TARGET(name)                                                     \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return ::posemls::fuzz::fuzzOne(name, data, size);                                \
  }
