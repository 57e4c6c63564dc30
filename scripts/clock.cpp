// Core clock estimate for scripts/tracer-instructions.sh: a chain of dependent integer adds
// retires one add per cycle, so adds per second is the clock of the core it runs on (the loop's
// own counter and branch run beside the chain). Prints the best of five runs in GHz.
#include <chrono>
#include <cstdio>

int main() {
    double best = 0.0;
    for (int rep = 0; rep < 5; ++rep) {
        unsigned long x = 0;
        const long n = 100000000;
        const auto a = std::chrono::steady_clock::now();
        for (long i = 0; i < n; ++i)
            asm volatile(
                "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
                : "+r"(x));
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
        if (10.0 * double(n) / s > best) best = 10.0 * double(n) / s;
        if (x != 10ul * (unsigned long)n) return 1;
    }
    std::printf("%.3f\n", best / 1e9);
    return 0;
}
