#pragma once
// Shared by the fuzz targets: what counts as an expected outcome. Bad input ends in
// inchm::InputError (exit code 2) and a solution gone bad in inchm::NumericalFailure (exit 3);
// any other exception is a finding, reported and turned into a crash so libFuzzer keeps the input.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>

#include "core/errors.hpp"

namespace inchm::fuzz {

template <class Body>
void expect_clean_failure(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const NumericalFailure&) {
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "fuzz: std::bad_alloc escaped (an allocation the input sized without a check)\n");
    std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: unexpected non-standard exception\n");
    std::abort();
  }
}

}  // namespace inchm::fuzz
