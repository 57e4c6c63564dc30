// bench: steady-state step timings per stage, velocity-solver comparison, a STREAM-style
// triad for the machine's memory bandwidth and a core-to-core round trip for its latency.
#include <algorithm>
#include <array>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

#include "cli.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/core/velocity.h"

namespace pyro::cli {

namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::ordered_json;

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Counter-based random numbers (SplitMix64 of seed and index): the same for any order.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
float uniform01(std::uint64_t seed, std::uint64_t i, std::uint64_t stream) {
    return float(mix(seed ^ mix(i * 8 + stream)) >> 40) * (1.0f / 16777216.0f);
}
Vec3 unitVector(std::uint64_t seed, std::uint64_t i) {
    const float z = 2.0f * uniform01(seed, i, 0) - 1.0f;
    const float a = 6.2831853f * uniform01(seed, i, 1);
    const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {s * std::cos(a), s * std::sin(a), z};
}

template <class Particles>
std::size_t bytesPerParticle(const Particles& p) {
    std::size_t b = 0;
    p.forEachField([&b](const auto& field) { b += sizeof(typename std::decay_t<decltype(field)>::value_type); });
    return b;
}

// Appends copies of existing particles (all fields) until there are `target`.
template <class Particles>
void replicate(Particles& p, std::size_t target) {
    const std::size_t n = p.size();
    if (n == 0 || target <= n) return;
    p.forEachField([&](auto& field) {
        field.resize(target);
        for (std::size_t i = n; i < target; ++i) field[i] = field[i % n];
    });
}

// ---- STREAM triad -----------------------------------------------------------------------

struct Bandwidth {
    double gbPerS = 0;     // best of the repeats, 10^9 bytes/s
    double bestMs = 0;
    std::size_t elements = 0;
    int repeats = 0;
};

Bandwidth measureTriad(std::size_t megabytesPerArray, int repeats) {
    const std::size_t n = std::max<std::size_t>(1, megabytesPerArray * 1024 * 1024 / sizeof(double));
    std::vector<double> a(n), b(n), c(n);
    const std::size_t grain = std::max<std::size_t>(4096, n / 256);
    auto forBlocks = [&](auto&& body) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                          [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); },
                          tbb::static_partitioner());
    };
    forBlocks([&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
            a[i] = 0.0;
            b[i] = 1.0 + double(i % 7);
            c[i] = 2.0 - double(i % 5);
        }
    });
    const double s = 3.0;
    Bandwidth bw;
    bw.elements = n;
    bw.repeats = repeats;
    bw.bestMs = 1e300;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        forBlocks([&](std::size_t i0, std::size_t i1) {
            double* __restrict pa = a.data();
            const double* __restrict pb = b.data();
            const double* __restrict pc = c.data();
            for (std::size_t i = i0; i < i1; ++i) pa[i] = pb[i] + s * pc[i];
        });
        bw.bestMs = std::min(bw.bestMs, msSince(t0));
    }
    // Keep the result observable so the loop cannot be dropped.
    volatile double sink = a[n / 2];
    (void)sink;
    // STREAM counts 3 words per element for the triad (two reads, one write).
    bw.gbPerS = 3.0 * double(sizeof(double)) * double(n) / (bw.bestMs * 1e-3) / 1e9;
    return bw;
}

json bandwidthJson(const Bandwidth& bw) {
    json j;
    j["triad_gb_per_s"] = bw.gbPerS;
    j["best_ms"] = bw.bestMs;
    j["array_mib"] = double(bw.elements * sizeof(double)) / (1024.0 * 1024.0);
    j["repeats"] = bw.repeats;
    return j;
}

// ---- core-to-core round trip ------------------------------------------------------------
// Two threads, one pinned to each of the first two CPUs the process may use, hand one cache
// line back and forth: each writes the next value and waits for the other's. A round trip is
// two transfers of the line between the cores, the cost every loop pays when one core reads
// what the other has just written (a fork-join, a reduction, an array half written by each).

struct Latency {
    bool measured = false;            // false when the process may use only one CPU
    double bestNs = 0, medianNs = 0;  // per round trip, over the repeats
    int cpus[2] = {-1, -1};           // the CPUs the threads were pinned to (-1: not pinned)
    int repeats = 0;
    long roundTrips = 0;              // per repeat
};

#if defined(__linux__)
// The first two CPUs of the process's affinity mask (fewer when it holds fewer).
std::vector<int> allowedCpus() {
    std::vector<int> out;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) != 0) return out;
    for (int c = 0; c < CPU_SETSIZE && out.size() < 2; ++c)
        if (CPU_ISSET(c, &set)) out.push_back(c);
    return out;
}
bool pinThisThread(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}
bool currentAffinity(cpu_set_t& set) { return pthread_getaffinity_np(pthread_self(), sizeof set, &set) == 0; }
#endif

Latency measureRoundTrip(int repeats, long roundTrips) {
    Latency lat;
    lat.repeats = repeats;
    lat.roundTrips = roundTrips;
#if defined(__linux__)
    const std::vector<int> cpus = allowedCpus();
    const bool pinned = cpus.size() == 2;
    cpu_set_t saved;
    const bool restore = pinned && currentAffinity(saved);
    if (pinned) {
        lat.cpus[0] = cpus[0];
        lat.cpus[1] = cpus[1];
    }
    // On one CPU the two spinning threads would take turns a time slice at a time.
    if (!pinned) return lat;
#else
    [[maybe_unused]] const bool pinned = false;
    if (std::thread::hardware_concurrency() < 2) return lat;
#endif
    std::atomic<bool> pinFailed{false};  // a refused pin: the times are then not between two known CPUs
    struct alignas(64) Line {
        std::atomic<long> value{0};
    };
    std::vector<double> ns;
    for (int r = 0; r < repeats; ++r) {
        Line line;
        std::thread other([&] {
#if defined(__linux__)
            if (pinned && !pinThisThread(lat.cpus[1])) pinFailed = true;
#endif
            for (long i = 0; i < roundTrips; ++i) {
                while (line.value.load(std::memory_order_acquire) != 2 * i + 1) {
                }
                line.value.store(2 * i + 2, std::memory_order_release);
            }
        });
#if defined(__linux__)
        if (pinned && !pinThisThread(lat.cpus[0])) pinFailed = true;
#endif
        const auto t0 = Clock::now();
        for (long i = 0; i < roundTrips; ++i) {
            line.value.store(2 * i + 1, std::memory_order_release);
            while (line.value.load(std::memory_order_acquire) != 2 * i + 2) {
            }
        }
        ns.push_back(msSince(t0) * 1e6 / double(roundTrips));
        other.join();
    }
#if defined(__linux__)
    if (restore) pthread_setaffinity_np(pthread_self(), sizeof saved, &saved);
#endif
    if (pinFailed) lat.cpus[0] = lat.cpus[1] = -1;
    std::sort(ns.begin(), ns.end());
    lat.measured = true;
    lat.bestNs = ns.front();
    lat.medianNs = ns[ns.size() / 2];
    return lat;
}

// The cost of one parallel loop on the threads TBB may use, as a stage of a step meets it: a
// loop of 8 chunks of `chunkUs` microseconds of work each (a spin on the clock, the same on
// any core), after a gap of `gapUs` of serial work, timed over `loops` loops. The overhead is
// the loop's time minus its work (the same chunks run one after another, timed in between)
// divided by the threads: what the fork (the other threads finding the chunks) and the join
// (the last chunk's end reaching the caller) cost.
struct ForkJoin {
    int threads = 1;
    double loopUs = 0, workUs = 0, overheadUs = 0;
};

ForkJoin measureForkJoin(int loops, double chunkUs, double gapUs) {
    auto spin = [](double microseconds) {
        const auto t0 = Clock::now();
        while (msSince(t0) * 1e3 < microseconds) {
        }
    };
    ForkJoin fj;
    fj.threads = ThreadLimit::available();
    constexpr std::size_t kChunks = 8;
    double total = 0, work = 0;
    for (int i = 0; i < loops; ++i) {
        spin(gapUs);
        auto t0 = Clock::now();
        parallelFor(kChunks, [&](std::size_t b, std::size_t e) {
            for (std::size_t c = b; c < e; ++c) spin(chunkUs);
        }, 1);
        total += msSince(t0) * 1e3;
        // The same chunks one after another on this thread: the work itself, spin overshoot
        // included.
        t0 = Clock::now();
        for (std::size_t c = 0; c < kChunks; ++c) spin(chunkUs);
        work += msSince(t0) * 1e3;
    }
    fj.loopUs = total / double(loops);
    fj.workUs = work / double(loops);
    fj.overheadUs = fj.loopUs - fj.workUs / double(std::max(1, std::min<int>(fj.threads, int(kChunks))));
    return fj;
}

json latencyJson(const Latency& lat) {
    json j;
    j["round_trip_ns"] = lat.measured ? json(lat.medianNs) : json(nullptr);
    j["best_round_trip_ns"] = lat.measured ? json(lat.bestNs) : json(nullptr);
    j["cpus"] = lat.cpus[0] >= 0 ? json::array({lat.cpus[0], lat.cpus[1]}) : json::array();
    j["repeats"] = lat.repeats;
    j["round_trips_per_repeat"] = lat.roundTrips;
    return j;
}

// ---- velocity solvers -------------------------------------------------------------------

struct SyntheticVortons {
    std::vector<Vec3> position, vorticity;
    std::vector<float> radius, volume;
    VortonSource source() const { return {position, vorticity, radius, volume}; }
};

// N vortons uniformly in a ball of radius 1 m, each representing 1/N of the ball's volume, core
// radius twice their spacing, carrying one of two vorticity fields:
//   random      an independent random vector per vorton (direction uniform, magnitude 0..10 1/s).
//               Not a vorticity field (its divergence is not zero) and with no correlation
//               between neighbours, so far-field sums cancel and the relative error is largest:
//               the worst case.
//   solenoidal  omega = curl(w A), A a sum of 16 random Fourier modes (wavelengths 0.5-2 m, at
//               least four core radii) and w = (1 - r^2)^2 a window vanishing at the surface:
//               divergence-free, as every vorticity field is, and smooth at the vortons' scale,
//               as a resolved flow is. Scaled to an rms |omega| of about 5 1/s.
enum class BallField { Random, Solenoidal };

SyntheticVortons makeBall(std::size_t n, std::uint64_t seed, BallField field) {
    SyntheticVortons v;
    v.position.reserve(n);
    const float vol = 4.18879020f / float(n);
    const float sigma = 2.0f * std::cbrt(vol);
    struct Mode { Vec3 k, a; float phase; };
    std::vector<Mode> modes;
    for (std::uint64_t m = 0; m < 16; ++m) {
        const float kMag = 3.14159265f * (1.0f + 3.0f * uniform01(seed + 1, m, 7));  // 2 pi / (2 .. 0.5 m)
        modes.push_back({unitVector(seed + 2, m) * kMag, unitVector(seed + 3, m), 6.2831853f * uniform01(seed + 1, m, 8)});
    }
    auto solenoidal = [&](Vec3 x) {
        const float r2 = lengthSquared(x), s = 1.0f - r2;
        Vec3 A, curlA;
        for (const Mode& md : modes) {
            const float th = dot(md.k, x) + md.phase;
            A += md.a * std::sin(th);
            curlA += cross(md.k, md.a) * std::cos(th);
        }
        // curl(w A) = grad w x A + w curl A,  grad w = -4 (1 - r^2) x
        return (cross(x * (-4.0f * s), A) + curlA * (s * s)) * 0.6f;
    };
    for (std::uint64_t i = 0; v.position.size() < n; ++i) {
        Vec3 p{2 * uniform01(seed, i, 2) - 1, 2 * uniform01(seed, i, 3) - 1, 2 * uniform01(seed, i, 4) - 1};
        if (lengthSquared(p) > 1.0f) continue;
        v.position.push_back(p);
        v.vorticity.push_back(field == BallField::Random ? unitVector(seed, i) * (10.0f * uniform01(seed, i, 5))
                                                         : solenoidal(p));
        v.radius.push_back(sigma);
        v.volume.push_back(vol);
    }
    return v;
}

const char* methodName(VelocityMethod m) {
    switch (m) {
    case VelocityMethod::Direct: return "direct";
    case VelocityMethod::Treecode: return "treecode";
    case VelocityMethod::Poisson: return "poisson";
    }
    return "?";
}

KernelKind parseKernel(const std::string& s) {
    if (s == "gaussian") return KernelKind::Gaussian;
    if (s == "winckelmans-leonard" || s == "wl") return KernelKind::WinckelmansLeonard;
    if (s == "tophat" || s == "top-hat") return KernelKind::TopHat;
    throw UsageError("--kernel: expected gaussian, winckelmans-leonard or tophat, got '" + s + "'");
}

json benchVelocity(std::size_t n, int repeats, const VelocitySettings& base, BallField field, bool print) {
    const SyntheticVortons v = makeBall(n, 12345, field);
    const char* fieldName = field == BallField::Random ? "random" : "solenoidal";
    const VortonSource src = v.source();
    std::vector<Vec3> reference(n), out(n);
    json j;
    j["vortons"] = n;
    j["field"] = fieldName;
    j["threads"] = ThreadLimit::available();
    j["theta"] = base.theta;
    j["grid_resolution"] = base.gridResolution;
    j["methods"] = json::object();
    double directMs = 0;
    if (print)
        std::printf("velocity at %zu vortons (ball of radius 1 m, %s vorticity), %d threads, best of %d\n", n,
                    fieldName, ThreadLimit::available(), repeats);
    for (VelocityMethod m : {VelocityMethod::Direct, VelocityMethod::Treecode, VelocityMethod::Poisson}) {
        VelocitySettings s = base;
        s.method = m;
        auto solver = makeVelocitySolver(s);
        std::vector<Vec3>& dst = m == VelocityMethod::Direct ? reference : out;
        double best = 1e300, bestUpdate = 0;
        for (int r = 0; r < repeats; ++r) {
            const auto t0 = Clock::now();
            solver->update(src);
            const double tu = msSince(t0);
            solver->velocityAt(src.position, dst);
            const double t = msSince(t0);
            if (t < best) {
                best = t;
                bestUpdate = tu;
            }
            if (gInterrupted) throw Failure("interrupted");
        }
        double err2 = 0, ref2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3 d = dst[i] - reference[i];
            err2 += double(lengthSquared(d));
            ref2 += double(lengthSquared(reference[i]));
        }
        const double rel = ref2 > 0 ? std::sqrt(err2 / ref2) : 0.0;
        if (m == VelocityMethod::Direct) directMs = best;
        json mj;
        mj["ms"] = best;
        mj["update_ms"] = bestUpdate;
        mj["rel_l2_error"] = rel;
        mj["speedup_vs_direct"] = best > 0 ? directMs / best : 0.0;
        j["methods"][methodName(m)] = mj;
        if (print)
            std::printf("  %-9s %10.2f ms  (build %8.2f ms)  rel L2 error %.2e  speed-up %6.1fx\n", methodName(m),
                        best, bestUpdate, rel, best > 0 ? directMs / best : 0.0);
    }
    return j;
}

// The scene's velocity solve (its method, kernel, theta and mollified cores) against direct
// summation on the last state's vortons: every point of the velocity grid's shape and every vorton.
json sceneAccuracy(const Simulation& sim) {
    const SolverSettings& so = sim.description().solver;
    VelocitySettings vs;
    vs.method = so.velocityMethod;
    vs.kernel = so.kernel;
    vs.theta = so.theta;
    vs.gridResolution = so.gridResolution;
    const Vortons& v = sim.vortons();
    const GridShape shape = sim.velocityGrid().shape();
    // The cores the scene's solve uses (auto-mollification raises them to a fraction of a cell).
    const float floor = mollifiedCoreRadius(so, shape);
    std::vector<float> radius(v.radius);
    for (float& r : radius) r = std::max(r, floor);
    const VortonSource src{v.position, v.vorticity, radius, v.volume};
    auto solve = [&](VelocitySettings s, UniformGrid<Vec3>& grid, std::vector<Vec3>& atVortons) {
        auto solver = makeVelocitySolver(s);
        solver->update(src);
        solver->fillGrid(shape, grid);
        atVortons.resize(src.size());
        solver->velocityAt(src.position, atVortons);
    };
    UniformGrid<Vec3> grid, reference;
    std::vector<Vec3> at, atReference;
    solve(vs, grid, at);
    VelocitySettings direct = vs;
    direct.method = VelocityMethod::Direct;
    solve(direct, reference, atReference);
    auto relL2 = [](const Vec3* a, const Vec3* b, std::size_t n) {
        double e2 = 0, r2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            e2 += double(lengthSquared(a[i] - b[i]));
            r2 += double(lengthSquared(b[i]));
        }
        return r2 > 0 ? std::sqrt(e2 / r2) : 0.0;
    };
    json j;
    j["theta"] = vs.theta;
    j["grid_points"] = reference.size();
    j["grid_rel_l2_error"] = relL2(grid.data(), reference.data(), reference.size());
    j["vorton_rel_l2_error"] = relL2(at.data(), atReference.data(), at.size());
    return j;
}

}  // namespace

int runBench(int argc, char** argv) {
    static const CommandSpec spec{
        "bench",
        "FILE [--frames N] [--threads T | --copies K] [--vortons V] [--tracers M] [--theta X] [--accuracy] [--json]\n"
        "       pyrograph-cli bench --velocity [--vortons V] [--threads T] [--json]\n"
        "       pyrograph-cli bench --bandwidth [--mb MB] [--threads T] [--json]\n"
        "       pyrograph-cli bench --latency [--repeat R] [--threads T] [--json]",
        "Time N steady-state steps of a scene filled to V vortons and M tracers and print\n"
        "milliseconds per step and per stage; or compare the velocity solvers; or measure memory\n"
        "bandwidth with a STREAM-style triad; or the round trip of a cache line between two cores.",
        "Filling: the caps are raised to V and M and the emitter rates scaled so that rate x\n"
        "lifetime reaches them (the steady state), each emitted vorton's core radius shrunk by the\n"
        "cube root of the rate's scale so the emitted fluid volume per second stays the preset's:\n"
        "the same fire resolved by more vortons. Without a lifetime the caps fill in about a second.\n"
        "The scene runs until both counts are reached (at most --max-fill frames or until they stop\n"
        "growing), then any shortfall is placed directly by copying existing particles (vorton\n"
        "volumes scaled to keep the total circulation).\n"
        "Then --warmup frames run untimed and N frames are timed.\n"
        "--copies K runs K identical simulations at once, one thread each, with their timed frames\n"
        "overlapping, and reports each copy's ms per step and, as ms_per_step, the harmonic mean\n"
        "(the copies' mean rate): K x (1 thread) / that is the ceiling of the speed-up on K threads\n"
        "that the machine's cores, shared with each other and with the host's other guests, leave\n"
        "for this workload.\n"
        "--json prints {\"ms_per_step\":..,\"vortons\":..,\"tracers\":..,\"threads\":..,\"stages\":{..},..}.\n"
        "With FILE, --bandwidth also measures the triad in the same run and reports the tracer\n"
        "passes (advect + tracer_transfer) against two bounds: reading and writing every tracer\n"
        "field once per step, and the bytes the passes move (44 per tracer and substep, 56 under\n"
        "Adams-Bashforth tracer advection, and 32 per frame).\n"
        "--velocity times direct summation, the treecode and the Poisson solver on V vortons\n"
        "(default 16384) in a ball, with the relative L2 error of each against direct summation;\n"
        "--field solenoidal (default) gives the ball a smooth divergence-free vorticity, --field\n"
        "random an independent random vector per vorton (not divergence-free: the worst case).\n"
        "With FILE, --theta overrides the preset's opening angle, and --accuracy compares the last\n"
        "state's velocity grid and vorton velocities (the scene's solver) with direct summation.\n"
        "--latency pins one thread to each of the first two CPUs the process may use and times a\n"
        "cache line handed back and forth between them (nanoseconds per round trip, the median of\n"
        "R repeats of 200,000): what each loop pays when one core reads what the other just wrote;\n"
        "and times a parallel loop of 8 chunks of 1.25 us of work on T threads (2,000 loops, each\n"
        "after 10 us of serial work): its overhead is its time minus the work divided by the threads.",
        {{"--frames", "N", "timed steps (default 100)"},
         {"--threads", "T", "worker threads (default: all cores)"},
         {"--copies", "K", "FILE: K simulations at once, one thread each (default 1)"},
         {"--vortons", "V", "vorton count (scene: raise the cap to V and fill)"},
         {"--tracers", "M", "tracer count (raise the cap to M and fill)"},
         {"--warmup", "W", "untimed steps after filling (default 10)"},
         {"--max-fill", "F", "frames allowed for filling (default 600)"},
         {"--grid-fill", "G", "velocity-grid points computed: around (default; those particles read) or whole"},
         {"--json", "", "print JSON instead of a table"},
         {"--velocity", "", "velocity-solver benchmark"},
         {"--theta", "X", "treecode opening angle (--velocity: default 0.5; FILE: overrides the preset's)"},
         {"--accuracy", "", "FILE: relative L2 error of the scene's velocity solve against direct summation"},
         {"--kernel", "K", "gaussian | winckelmans-leonard | tophat (default gaussian)"},
         {"--grid", "R", "Poisson grid resolution for --velocity (default 32)"},
         {"--field", "F", "vorticity of the --velocity ball: solenoidal (default) or random"},
         {"--repeat", "R", "repeats for --velocity (default 3) / --bandwidth (default 10) / --latency (default 5)"},
         {"--bandwidth", "", "STREAM-style triad bandwidth"},
         {"--mb", "MB", "MiB per triad array (default 128)"},
         {"--latency", "", "core-to-core round trip of a cache line"}},
        0,
        1};
    Args args(spec, argc, argv, 2);
    if (args.help()) {
        std::cout << spec.helpText();
        return kExitOk;
    }
    const std::string cmd = argv[1];
    const bool velocity = args.has("--velocity") || cmd == "bench-velocity";
    const bool bandwidth = args.has("--bandwidth") || cmd == "bench-bandwidth";
    const bool latency = args.has("--latency");
    const bool asJson = args.has("--json");
    const bool sceneMode = !args.positional().empty();
    if (!sceneMode && !velocity && !bandwidth && !latency)
        throw UsageError("needs FILE, --velocity, --bandwidth or --latency");
    if (latency && (sceneMode || velocity)) throw UsageError("--latency runs on its own: give no FILE or --velocity");
    if (sceneMode && velocity) throw UsageError("--velocity uses synthetic vortons: give no FILE");
    const int copies = int(args.integer("--copies", 1, 64).value_or(1));
    if (copies > 1 && !sceneMode) throw UsageError("--copies needs FILE");
    if (copies > 1 && args.has("--threads")) throw UsageError("--copies runs one thread per copy: give no --threads");
    const int threads = copies > 1 ? copies : int(args.integer("--threads", 1, 1024).value_or(0));
    ThreadLimit limit(threads);
    const int usedThreads = ThreadLimit::available();

    std::optional<Bandwidth> bw;
    if (bandwidth) {
        const auto mb = std::size_t(args.integer("--mb", 1, 65536).value_or(128));
        const int reps = int(args.integer("--repeat", 1, 1000).value_or(10));
        bw = measureTriad(mb, reps);
    }

    if (!sceneMode) {
        json j;
        if (velocity) {
            VelocitySettings vs;
            vs.theta = float(args.number("--theta", 0.0, 2.0).value_or(0.5));
            vs.gridResolution = int(args.integer("--grid", 4, 512).value_or(32));
            if (auto k = args.value("--kernel")) vs.kernel = parseKernel(*k);
            const auto n = std::size_t(args.integer("--vortons", 1, 10000000).value_or(16384));
            const int reps = int(args.integer("--repeat", 1, 1000).value_or(3));
            const std::string field = args.value("--field").value_or("solenoidal");
            if (field != "solenoidal" && field != "random")
                throw UsageError("--field: expected solenoidal or random, got '" + field + "'");
            j["velocity"] = benchVelocity(n, reps, vs, field == "random" ? BallField::Random : BallField::Solenoidal,
                                          !asJson);
        }
        if (latency) {
            const Latency lat = measureRoundTrip(int(args.integer("--repeat", 1, 1000).value_or(5)), 200000);
            j["latency"] = latencyJson(lat);
            const ForkJoin fj = measureForkJoin(2000, 1.25, 10.0);
            j["latency"]["fork_join"] = {{"threads", fj.threads}, {"chunks", 8}, {"work_us", fj.workUs},
                                         {"loop_us", fj.loopUs}, {"overhead_us", fj.overheadUs}};
            if (!asJson) {
                if (!lat.measured)
                    std::printf("core-to-core round trip: not measured (the process may use only one CPU)\n");
                else if (lat.cpus[0] >= 0)
                    std::printf("core-to-core round trip: %.1f ns (CPUs %d and %d, median of %d; best %.1f ns)\n",
                                lat.medianNs, lat.cpus[0], lat.cpus[1], lat.repeats, lat.bestNs);
                else
                    std::printf("core-to-core round trip: %.1f ns (threads not pinned; median of %d; best %.1f ns)\n",
                                lat.medianNs, lat.repeats, lat.bestNs);
                std::printf("parallel loop of 8 chunks, %.1f us of work, on %d thread%s: %.2f us, %.2f us over work / threads\n",
                            fj.workUs, fj.threads, fj.threads == 1 ? "" : "s", fj.loopUs, fj.overheadUs);
            }
        }
        if (bw) {
            j["bandwidth"] = bandwidthJson(*bw);
            j["bandwidth"]["threads"] = usedThreads;
            if (!asJson)
                std::printf("triad bandwidth: %.2f GB/s (%d threads, 3 arrays of %.0f MiB, best of %d: %.2f ms)\n",
                            bw->gbPerS, usedThreads, double(bw->elements * sizeof(double)) / 1048576.0, bw->repeats,
                            bw->bestMs);
        }
        if (asJson) std::cout << j.dump(1) << "\n";
        return kExitOk;
    }

    // ---- scene benchmark ----
    const int frames = int(args.integer("--frames", 1, 10000000).value_or(100));
    const int warmup = int(args.integer("--warmup", 0, 10000000).value_or(10));
    const int maxFill = int(args.integer("--max-fill", 0, 10000000).value_or(600));
    const std::string gridFill = args.value("--grid-fill").value_or("around");
    if (gridFill != "around" && gridFill != "whole")
        throw UsageError("--grid-fill: expected around or whole, got '" + gridFill + "'");
    const auto vArg = args.integer("--vortons", 1, 100000000);
    const auto tArg = args.integer("--tracers", 0, 1000000000);

    LoadedScene s = loadScene(args.positional()[0]);
    SimulationDesc desc = s.scene.simulation;
    desc.solver.gridFill = gridFill == "whole" ? VelocityGridFill::Whole : VelocityGridFill::AroundParticles;
    if (auto theta = args.number("--theta", 0.0, 2.0)) desc.solver.theta = float(*theta);
    if (vArg) desc.solver.maxVortons = std::uint32_t(*vArg);
    if (tArg) desc.solver.maxTracers = std::uint32_t(*tArg);
    const std::size_t targetV = desc.solver.maxVortons;
    const std::size_t targetT = desc.solver.maxTracers;
    // Steady state at the asked counts: emission rates scaled so that rate x lifetime is the
    // count (2% over, so the cap is what holds it), and each emitted vorton shrunk so that the
    // fluid volume emitted per second (rate x 8 sigma^3) stays the preset's. The bench then times
    // the same fire resolved by more vortons, not more fluid piled into the same space. Without
    // a lifetime, the rates fill the caps in about one simulated second.
    double sumV = 0, sumT = 0;
    for (const auto& e : desc.emitters) {
        sumV += e.vortonRate;
        sumT += e.tracerRate;
    }
    auto scaleFor = [](std::size_t target, double rate, float maxAge) {
        if (!(rate > 0)) return 1.0;
        const double seconds = maxAge > 0.0f ? double(maxAge) / 1.02 : 1.0;
        return std::max(1.0, double(target) / (rate * seconds));
    };
    const double kV = scaleFor(targetV, sumV, desc.lifetime.vortonMaxAge);
    const double kT = scaleFor(targetT, sumT, desc.lifetime.tracerMaxAge);
    for (auto& e : desc.emitters) {
        e.vortonRate = float(e.vortonRate * kV);
        e.tracerRate = float(e.tracerRate * kT);
        e.vortonRadius = float(e.vortonRadius / std::cbrt(kV));
    }

    // Fills one simulation to the counts, runs the warm-up, waits at `sync` (when copies run at
    // once, so that every copy's timed frames overlap), then times the frames.
    struct Timing {
        int fillFrames = 0;
        std::size_t placedV = 0, placedT = 0;
        std::array<double, kStageCount> stageSum{};
        double vSum = 0, tSum = 0, subSum = 0, pointSum = 0, computedSum = 0, lateSum = 0;
        std::vector<double> frameMs;
        std::vector<Clock::time_point> frameEnd;
        bool interrupted = false;
    };
    auto run = [&](Simulation& sim, ProgressBar* bar, std::barrier<>* sync) {
        Timing r;
        auto progress = [&](double at, const std::string& what) {
            if (bar) bar->update(at, what);
            return gInterrupted != 0;
        };
        int lastGrowth = 0;
        std::size_t prevV = sim.vortons().size(), prevT = sim.tracers().size();
        auto reached = [&]() {
            return sim.vortons().size() * 1000 >= targetV * 995 && sim.tracers().size() * 1000 >= targetT * 995;
        };
        while (r.fillFrames < maxFill && !reached()) {
            sim.step();
            ++r.fillFrames;
            const std::size_t nv = sim.vortons().size(), nt = sim.tracers().size();
            if (nv > prevV || nt > prevT) lastGrowth = r.fillFrames;
            prevV = std::max(prevV, nv);
            prevT = std::max(prevT, nt);
            if (r.fillFrames - lastGrowth > 60) break;  // counts have stopped growing (lifetimes, bursts)
            if (progress(double(r.fillFrames),
                         "filling: " + std::to_string(nv) + " vortons, " + std::to_string(nt) + " tracers"))
                break;
        }
        // Place any shortfall directly.
        {
            Vortons& v = sim.mutableVortons();
            const std::size_t n = v.size();
            if (n > 0 && n < targetV) {
                replicate(v, targetV);
                r.placedV = targetV - n;
                const float keep = float(double(n) / double(targetV));  // total strength is conserved
                for (std::size_t i = 0; i < targetV; ++i) {
                    v.volume[i] *= keep;
                    if (i >= n) v.position[i] += unitVector(7, i) * (0.5f * v.radius[i]);
                }
            }
            Tracers& t = sim.mutableTracers();
            const std::size_t m = t.size();
            if (m > 0 && m < targetT) {
                replicate(t, targetT);
                r.placedT = targetT - m;
                for (std::size_t i = m; i < targetT; ++i)
                    t.position[i] += unitVector(11, i) * (0.5f * std::max(t.radius[i], 0.01f));
            }
        }
        for (int w = 0; w < warmup && !gInterrupted; ++w) {
            sim.step();
            progress(double(maxFill + w + 1), "warm-up");
        }
        if (sync) sync->arrive_and_wait();
        for (int f = 0; f < frames; ++f) {
            const auto t0 = Clock::now();
            sim.step();
            r.frameEnd.push_back(Clock::now());
            r.frameMs.push_back(std::chrono::duration<double, std::milli>(r.frameEnd.back() - t0).count());
            const Diagnostics& d = sim.diagnostics();
            for (int k = 0; k < kStageCount; ++k) r.stageSum[std::size_t(k)] += d.stageMs[std::size_t(k)];
            r.vSum += double(d.vortons);
            r.tSum += double(d.tracers);
            r.subSum += d.substeps;
            r.pointSum += double(d.gridPoints);
            r.computedSum += double(d.gridPointsComputed);
            r.lateSum += double(d.farMidpoints);
            if (progress(double(maxFill + warmup + f + 1), "timing")) break;
        }
        r.interrupted = gInterrupted != 0;
        return r;
    };

    // With --copies K, K identical simulations run at once, one thread each (each in a task arena
    // of one thread, so its parallel loops run serially on it), and their timed frames overlap:
    // what the machine gives K copies of this workload that never wait for each other, the
    // ceiling for the speed-up of one simulation on K threads.
    std::vector<Simulation> sims;
    for (int c = 0; c < copies; ++c) sims.emplace_back(desc);
    std::vector<Timing> timings(static_cast<std::size_t>(copies));
    ProgressBar bar("bench " + desc.name, double(maxFill + warmup + frames), !asJson && stderrIsTerminal());
    if (copies == 1) {
        timings[0] = run(sims[0], &bar, nullptr);
    } else {
        std::barrier<> sync(copies);
        std::vector<std::thread> workers;
        for (int c = 0; c < copies; ++c)
            workers.emplace_back([&, c] {
                tbb::task_arena one(1);
                one.execute([&] { timings[std::size_t(c)] = run(sims[std::size_t(c)], c == 0 ? &bar : nullptr, &sync); });
            });
        for (std::thread& w : workers) w.join();
    }
    for (const Timing& t : timings)
        if (t.interrupted) return kExitInterrupted;
    bar.finish();
    const Simulation& sim = sims[0];
    const Timing& first = timings[0];
    const int fillFrames = first.fillFrames;
    const std::size_t placedV = first.placedV, placedT = first.placedT;
    const std::array<double, kStageCount>& stageSum = first.stageSum;
    const double vSum = first.vSum, tSum = first.tSum, subSum = first.subSum, pointSum = first.pointSum,
                 computedSum = first.computedSum, lateSum = first.lateSum;
    // Copies: each copy's mean over the frames that ended while every copy was still timing
    // (the copies run at slightly different speeds; the last one's tail runs alone).
    std::vector<double> copyMs;
    if (copies > 1) {
        Clock::time_point overlapEnd = Clock::time_point::max();
        for (const Timing& t : timings)
            if (!t.frameEnd.empty()) overlapEnd = std::min(overlapEnd, t.frameEnd.back());
        for (const Timing& t : timings) {
            double sum = 0;
            std::size_t n = 0;
            for (std::size_t f = 0; f < t.frameMs.size() && t.frameEnd[f] <= overlapEnd; ++f, ++n) sum += t.frameMs[f];
            // A copy so much slower (a loaded machine) that none of its frames ended inside the
            // overlap: its mean over all its frames, rather than no figure.
            if (n == 0)
                for (; n < t.frameMs.size(); ++n) sum += t.frameMs[n];
            copyMs.push_back(n > 0 ? sum / double(n) : 0.0);
        }
    }
    // With copies, ms per step at the copies' mean rate (the harmonic mean of theirs: K steps in
    // the time one copy alone would take K x this), so that the ceiling is 2 x (1 thread) / this.
    double totalMs = std::accumulate(first.frameMs.begin(), first.frameMs.end(), 0.0);
    if (copies > 1) {
        double rate = 0;  // steps per ms, all copies
        for (double ms : copyMs) rate += ms > 0 ? 1.0 / ms : 0.0;
        totalMs = rate > 0 ? double(copies) / rate * double(frames) : 0.0;
    }
    const double nF = double(frames);
    const double msPerStep = totalMs / nF;
    const std::size_t bpv = bytesPerParticle(sim.vortons()), bpt = bytesPerParticle(sim.tracers());
    const double tracerPassMs = (stageSum[std::size_t(StageId::Advect)] + stageSum[std::size_t(StageId::TracerTransfer)]) / nF;

    json j;
    j["scene"] = desc.name;
    j["ms_per_step"] = msPerStep;
    j["vortons"] = vSum / nF;
    j["tracers"] = tSum / nF;
    j["threads"] = copies > 1 ? 1 : usedThreads;
    j["frames"] = frames;
    if (copies > 1) {
        j["copies"] = copies;
        j["copy_ms_per_step"] = json::array();
        for (double ms : copyMs) j["copy_ms_per_step"].push_back(ms);
        // Each copy's mean counts over its timed frames: the copies simulate the same scene.
        j["copy_vortons"] = json::array();
        j["copy_tracers"] = json::array();
        for (const Timing& t : timings) {
            j["copy_vortons"].push_back(t.vSum / nF);
            j["copy_tracers"].push_back(t.tSum / nF);
        }
    }
    j["substeps"] = subSum / nF;
    j["stages"] = json::object();
    for (StageId id : defaultStages()) j["stages"][stageName(id)] = stageSum[std::size_t(id)] / nF;
    j["fill"] = {{"frames", fillFrames}, {"placed_vortons", placedV}, {"placed_tracers", placedT}};
    j["bytes_per_vorton"] = bpv;
    j["bytes_per_tracer"] = bpt;
    j["tracer_pass_ms"] = tracerPassMs;
    j["peak_rss_mb"] = double(peakRssBytes()) / 1048576.0;
    j["grid_fill"] = gridFill;
    j["grid_points"] = pointSum / nF;                   // per step, of the last substep's velocity grid
    j["grid_points_computed"] = computedSum / nF;       // of those, computed by the velocity stage
    j["far_midpoints"] = lateSum / nF;                  // particles per step advected after completing the grid
    if (args.has("--accuracy")) j["accuracy"] = sceneAccuracy(sim);
    double boundMs = 0;
    if (bw) {
        // Bound: every tracer field read and written once per step at the triad bandwidth.
        boundMs = tSum / nF * double(bpt) * 2.0 / (bw->gbPerS * 1e9) * 1e3;
        j["bandwidth"] = bandwidthJson(*bw);
        j["tracer_bound_ms"] = boundMs;
        j["tracer_pass_vs_bound"] = boundMs > 0 ? tracerPassMs / boundMs : 0.0;
        // Bound from the bytes the two passes actually move per tracer and step: advection reads
        // position and age (and, under Adams-Bashforth, the stored velocity) and writes
        // position, velocity and age every substep (16 or 28, + 28 bytes); the transfer reads the
        // position and writes the five scalars once per frame (12 + 20 bytes; the density comes
        // from the temperature it has just written, still in cache).
        const bool extrapolating = desc.solver.tracerAdvection == pyro::TracerAdvection::AdamsBashforth2;
        const double advectBytes = extrapolating ? 56.0 : 44.0;
        const double moved = advectBytes * (subSum / nF) + 32.0;
        const double movedMs = tSum / nF * moved / (bw->gbPerS * 1e9) * 1e3;
        j["tracer_bytes_moved_per_step"] = moved;
        j["tracer_moved_bound_ms"] = movedMs;
        j["tracer_pass_vs_moved_bound"] = movedMs > 0 ? tracerPassMs / movedMs : 0.0;
    }
    if (asJson) {
        std::cout << j.dump(1) << "\n";
        return kExitOk;
    }
    std::printf("bench %s: %.0f vortons, %.0f tracers, %d threads, %d timed steps (%.2f substeps)\n", desc.name.c_str(),
                vSum / nF, tSum / nF, usedThreads, frames, subSum / nF);
    std::printf("fill: %d frames, %zu vortons and %zu tracers placed directly\n", fillFrames, placedV, placedT);
    std::printf("%-16s %10s %7s\n", "stage", "ms", "share");
    double stagesTotal = 0;
    for (StageId id : defaultStages()) stagesTotal += stageSum[std::size_t(id)] / nF;
    for (StageId id : defaultStages()) {
        const double ms = stageSum[std::size_t(id)] / nF;
        std::printf("%-16s %10.3f %6.1f%%\n", stageName(id), ms, stagesTotal > 0 ? 100.0 * ms / stagesTotal : 0.0);
    }
    std::printf("%-16s %10.3f\n", "ms per step", msPerStep);
    if (copies > 1) {
        std::printf("%d copies at once, one thread each; ms per step of each:", copies);
        for (double ms : copyMs) std::printf(" %.3f", ms);
        std::printf(" (the stages above are the first copy's)\n");
    }
    std::printf("bytes per vorton %zu, per tracer %zu; peak RSS %.1f MiB\n", bpv, bpt,
                double(peakRssBytes()) / 1048576.0);
    if (j.contains("accuracy")) {
        const json& a = j["accuracy"];
        std::printf("velocity solve (theta %.2f) vs direct summation: grid rel L2 %.2e over %d points, vortons %.2e\n",
                    a["theta"].get<double>(), a["grid_rel_l2_error"].get<double>(), a["grid_points"].get<int>(),
                    a["vorton_rel_l2_error"].get<double>());
    }
    if (bw)
        std::printf("tracer passes %.3f ms vs bandwidth bound %.3f ms (triad %.2f GB/s): %.2fx\n", tracerPassMs, boundMs,
                    bw->gbPerS, boundMs > 0 ? tracerPassMs / boundMs : 0.0);
    return kExitOk;
}

}  // namespace pyro::cli
