// libFuzzer entry point over tests/fuzz/harness.cpp. Build with scripts/fuzz.sh.
#include <cstdio>
#include <cstdlib>

#include "harness.h"
#include "pyrograph/core/parallel.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // One worker thread: the fuzzer runs with -jobs=1 beside other work, and the
    // simulation is deterministic at any thread count anyway.
    static pyro::ThreadLimit limit(1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
    const pyro::fuzz::RunResult r = pyro::fuzz::runOne(data, size);
    if (!r.violation.empty()) {
        std::fprintf(stderr, "pyrograph fuzz invariant violated: %s\n", r.violation.c_str());
        std::abort();
    }
    return 0;
}
