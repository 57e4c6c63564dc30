// OpenVDB bake. The simulation's point grids are resampled (trilinearly, by core's own
// UniformGrid::sample) onto dense slabs at the bake voxel size, and OpenVDB's
// tools::copyFromDense turns each slab into sparse leaves and tiles, dropping values within
// the tolerance of the background. Slabs bound the memory a frame needs.
#include "pyrograph/bake/vdb_bake.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <system_error>

#include <openvdb/openvdb.h>
#include <openvdb/io/File.h>
#include <openvdb/tools/Dense.h>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/preset.h"

namespace pyro::bake {

namespace fs = std::filesystem;

namespace {

void initOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

// Dense slabs hold at most this many voxels (about 28 bytes each for the five grids).
constexpr std::uint64_t kSlabVoxels = 4ull * 1024 * 1024;

struct IndexBox {
    openvdb::Coord lo, hi;
    bool empty = true;
    std::uint64_t voxels() const {
        if (empty) return 0;
        return std::uint64_t(hi.x() - lo.x() + 1) * std::uint64_t(hi.y() - lo.y() + 1) *
               std::uint64_t(hi.z() - lo.z() + 1);
    }
};

// Voxel centres (index * voxelSize) that lie inside the grid's point bounds.
IndexBox indexBoxOf(const GridShape& shape, float voxelSize, std::uint64_t maxVoxels, const char* what) {
    IndexBox box;
    if (shape.nx < 2 || shape.ny < 2 || shape.nz < 2) return box;
    const Box b = shape.bounds();
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::ceil(double(b.min[a]) / double(voxelSize));
        hi[a] = std::floor(double(b.max[a]) / double(voxelSize));
        if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]))
            throw BakeError(std::string(what) + " grid has non-finite bounds");
        if (hi[a] < lo[a]) return box;
        if (std::abs(lo[a]) > 1e9 || std::abs(hi[a]) > 1e9)
            throw BakeError(std::string(what) + " grid extends beyond the index range of OpenVDB at voxel size " +
                            std::to_string(voxelSize) + " m");
    }
    const double count = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
    if (count > double(maxVoxels))
        throw BakeError(std::string(what) + " grid needs " + std::to_string(std::uint64_t(count)) +
                        " voxels at voxel size " + std::to_string(voxelSize) + " m (limit " +
                        std::to_string(maxVoxels) + "): raise the voxel size");
    box.lo = openvdb::Coord(int(lo[0]), int(lo[1]), int(lo[2]));
    box.hi = openvdb::Coord(int(hi[0]), int(hi[1]), int(hi[2]));
    box.empty = false;
    return box;
}

// Splits box along x (the slowest axis of OpenVDB's ZYX dense layout) into slabs whose
// boundaries fall on leaf-node boundaries, each holding at most kSlabVoxels voxels.
template <class Fn>
bool forEachSlab(const IndexBox& box, const std::function<bool()>& cancelled, Fn&& fn) {
    if (box.empty) return true;
    const std::uint64_t plane = std::uint64_t(box.hi.y() - box.lo.y() + 1) * std::uint64_t(box.hi.z() - box.lo.z() + 1);
    const int leaf = int(openvdb::FloatTree::LeafNodeType::DIM);
    int width = int(std::max<std::uint64_t>(1, kSlabVoxels / std::max<std::uint64_t>(plane, 1)));
    width = std::max(leaf, width / leaf * leaf);
    int x0 = box.lo.x();
    while (x0 <= box.hi.x()) {
        if (cancelled && cancelled()) return false;
        // Next leaf-aligned boundary at least `width` beyond x0's leaf origin.
        const int origin = x0 & ~(leaf - 1);
        const int x1 = std::min(box.hi.x(), origin + width - 1);
        fn(openvdb::CoordBBox(openvdb::Coord(x0, box.lo.y(), box.lo.z()), openvdb::Coord(x1, box.hi.y(), box.hi.z())));
        x0 = x1 + 1;
    }
    return true;
}

// Calls fill(offset, worldPosition) for every voxel of the slab, in parallel over x planes.
template <class Fill>
void forEachVoxel(const openvdb::CoordBBox& slab, float voxelSize, Fill&& fill) {
    const openvdb::Coord dim = slab.dim();
    const std::size_t yStride = std::size_t(dim.z());
    const std::size_t xStride = std::size_t(dim.y()) * yStride;
    pyro::parallelFor(
        std::size_t(dim.x()),
        [&](std::size_t i0, std::size_t i1) {
            for (std::size_t i = i0; i < i1; ++i) {
                const float x = float(slab.min().x() + int(i)) * voxelSize;
                for (int j = 0; j < dim.y(); ++j) {
                    const float y = float(slab.min().y() + j) * voxelSize;
                    std::size_t o = i * xStride + std::size_t(j) * yStride;
                    for (int k = 0; k < dim.z(); ++k, ++o) {
                        const float z = float(slab.min().z() + k) * voxelSize;
                        fill(o, Vec3{x, y, z});
                    }
                }
            }
        },
        1);
}

template <class GridT>
typename GridT::Ptr makeGrid(const char* name, const openvdb::math::Transform::Ptr& xform,
                             const BakeSettings& s, const char* units,
                             typename GridT::ValueType background = openvdb::zeroVal<typename GridT::ValueType>()) {
    auto grid = GridT::create(background);
    grid->setName(name);
    grid->setTransform(xform);
    grid->setSaveFloatAsHalf(s.halfPrecision);
    grid->insertMeta("units", openvdb::StringMetadata(units));
    return grid;
}

}  // namespace

std::string openVdbVersion() { return OPENVDB_LIBRARY_VERSION_STRING; }

BakeSettings settingsFrom(const nodes::OutputSettings& output) {
    BakeSettings s;
    s.voxelSize = output.voxelSize;
    s.halfPrecision = output.halfPrecision;
    s.compress = output.compress;
    return s;
}

std::string checkFrameFile(const std::filesystem::path& path) {
    try {
        initOpenVdb();
        openvdb::io::File f(path.string());
        f.open();
        auto grids = f.getGrids();
        f.close();
        std::set<std::string> names;
        for (const auto& g : *grids) names.insert(g->getName());
        if (names != std::set<std::string>{"density", "flame", "fuel", "temperature", "vel"})
            return path.string() + ": not the five grids density, flame, fuel, temperature, vel";
        return {};
    } catch (const std::exception& e) {
        return path.string() + ": " + e.what();
    }
}

std::string frameFileName(const std::string& name, int frame) {
    std::string clean;
    for (char c : name) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                        c == '_' || c == '.';
        clean.push_back(ok ? c : '_');
    }
    // File names are limited to 255 bytes: the name keeps its first 200 characters, which leaves
    // room for the frame number, ".vdb" and a writer's ".tmp".
    if (clean.size() > kMaxFileStemLength) clean.resize(kMaxFileStemLength);
    if (clean.empty() || clean == "." || clean == "..") clean = "bake";
    char num[16];
    std::snprintf(num, sizeof num, "%04d", frame);
    return clean + "." + num + ".vdb";
}

namespace {

// Why the .vdb file at `path` does not end in a whole grid named `last`, or nothing when it
// does. The file is written front to back, so a write that failed (a full disk, a file size
// or quota limit) leaves a prefix of it, whose last grid is cut short or missing: reading that
// one grid back proves the file whole.
std::optional<std::string> readBackProblem(const fs::path& path, const std::string& last) {
    try {
        openvdb::io::File in(path.string());
        in.setCopyMaxBytes(0);  // read it in place, without a private copy
        in.open();              // the header and the grid descriptors
        const openvdb::GridBase::Ptr grid = in.readGrid(last);
        in.close();
        if (!grid) return "no grid " + last;
        return std::nullopt;
    } catch (const std::exception& e) {
        // A cut-short file can hand OpenVDB garbage as a grid type name, which its message
        // quotes whole: keep the first 120 printable characters, runs of blanks as one.
        std::string brief;
        for (const char* c = e.what(); *c && brief.size() < 120; ++c) {
            const unsigned char u = static_cast<unsigned char>(*c);
            if (u < 0x20 || u >= 0x7f || u == ' ') {
                if (!brief.empty() && brief.back() != ' ') brief.push_back(' ');
            } else {
                brief.push_back(*c);
            }
        }
        while (!brief.empty() && brief.back() == ' ') brief.pop_back();
        return brief.size() == 120 ? brief + "..." : brief;
    }
}

}  // namespace

bool writeFrame(const Simulation& sim, const fs::path& file, const BakeSettings& s,
                const std::function<bool()>& cancel) {
    if (!(s.voxelSize > 0.0f) || !std::isfinite(s.voxelSize))
        throw BakeError("voxel size must be a positive number of metres, got " + std::to_string(s.voxelSize));
    initOpenVdb();

    // A grid too big for the memory guard: the message names the frame's file.
    auto boxOf = [&](const GridShape& shape, const char* what) {
        try {
            return indexBoxOf(shape, s.voxelSize, s.maxVoxelsPerFrame, what);
        } catch (const BakeError& e) {
            throw BakeError(file.string() + ": " + e.what());
        }
    };
    const auto xform = openvdb::math::Transform::createLinearTransform(double(s.voxelSize));
    auto density = makeGrid<openvdb::FloatGrid>("density", xform, s, "smoke mass fraction");
    auto flame = makeGrid<openvdb::FloatGrid>("flame", xform, s, "flame mass fraction");
    auto fuel = makeGrid<openvdb::FloatGrid>("fuel", xform, s, "fuel mass fraction");
    const float ambient = sim.description().fluid.ambientTemperature;
    // Absolute temperatures have the ambient air as background, not zero, so that grid is
    // not a fog volume (whose background must be 0).
    auto temperature = makeGrid<openvdb::FloatGrid>("temperature", xform, s,
                                                    s.absoluteTemperature ? "K" : "K above ambient",
                                                    s.absoluteTemperature ? ambient : 0.0f);
    auto vel = makeGrid<openvdb::Vec3SGrid>("vel", xform, s, "m/s");
    for (auto* g : {density.get(), flame.get(), fuel.get()}) g->setGridClass(openvdb::GRID_FOG_VOLUME);
    temperature->setGridClass(s.absoluteTemperature ? openvdb::GRID_UNKNOWN : openvdb::GRID_FOG_VOLUME);
    vel->setGridClass(openvdb::GRID_UNKNOWN);
    vel->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);

    // Scalars from the fused transfer grid.
    const UniformGrid<FluidSample>& fluidGrid = sim.fluidGrid();
    if (!fluidGrid.empty()) {
        const IndexBox box = boxOf(fluidGrid.shape(), "fluid");
        const float tol = s.tolerance;
        const float tempOffset = s.absoluteTemperature ? 0.0f : ambient;
        const bool ok = forEachSlab(box, cancel, [&](const openvdb::CoordBBox& slab) {
            openvdb::tools::Dense<float> dDensity(slab), dFlame(slab), dFuel(slab), dTemp(slab);
            forEachVoxel(slab, s.voxelSize, [&](std::size_t o, Vec3 p) {
                const FluidSample f = fluidGrid.sample(p);
                dDensity.setValue(o, f.smoke);
                dFlame.setValue(o, f.flame);
                dFuel.setValue(o, f.fuel);
                dTemp.setValue(o, f.temperature - tempOffset);
            });
            openvdb::tools::copyFromDense(dDensity, *density, tol);
            openvdb::tools::copyFromDense(dFlame, *flame, tol);
            openvdb::tools::copyFromDense(dFuel, *fuel, tol);
            openvdb::tools::copyFromDense(dTemp, *temperature, tol);
        });
        if (!ok) return false;
    }
    // Velocity from the velocity grid.
    const UniformGrid<Vec3>& velocityGrid = sim.velocityGrid();
    if (!velocityGrid.empty()) {
        const IndexBox box = boxOf(velocityGrid.shape(), "velocity");
        const openvdb::Vec3s tol(s.tolerance);
        const bool ok = forEachSlab(box, cancel, [&](const openvdb::CoordBBox& slab) {
            openvdb::tools::Dense<openvdb::Vec3s> dVel(slab);
            forEachVoxel(slab, s.voxelSize, [&](std::size_t o, Vec3 p) {
                const Vec3 v = velocityGrid.sample(p);
                dVel.setValue(o, openvdb::Vec3s(v.x, v.y, v.z));
            });
            openvdb::tools::copyFromDense(dVel, *vel, tol);
        });
        if (!ok) return false;
    }
    if (cancel && cancel()) return false;

    openvdb::GridPtrVec grids{density, flame, temperature, vel, fuel};  // fuel last: see below
    openvdb::MetaMap meta;
    meta.insertMeta("creator", openvdb::StringMetadata("pyrograph"));
    meta.insertMeta("scene", openvdb::StringMetadata(sim.description().name));
    meta.insertMeta("frame", openvdb::Int64Metadata(std::int64_t(sim.diagnostics().frame)));
    meta.insertMeta("time", openvdb::DoubleMetadata(sim.diagnostics().time));
    meta.insertMeta("voxel_size", openvdb::FloatMetadata(s.voxelSize));
    meta.insertMeta("ambient_temperature", openvdb::FloatMetadata(ambient));

    // ".NAME.tmp-PID-N" beside the frame, as every atomic writer here names its temporaries:
    // one a SIGKILL leaves behind is removed by the next bake into the directory
    // (removeStaleFrameTemporaries).
    const fs::path tmp = nodes::temporaryPathFor(file);
    try {
        openvdb::io::File out(tmp.string());
        std::uint32_t compression = openvdb::io::COMPRESS_NONE;
        if (s.compress) {
            compression = openvdb::io::COMPRESS_ACTIVE_MASK;
            if (openvdb::io::Archive::hasBloscCompression()) compression |= openvdb::io::COMPRESS_BLOSC;
            else if (openvdb::io::Archive::hasZLibCompression()) compression |= openvdb::io::COMPRESS_ZIP;
        }
        out.setCompression(compression);
        out.write(grids, meta);
        out.close();
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw BakeError(tmp.string() + ": cannot write: " + e.what());
    }
    // io::File writes through a stream whose failures it does not report: on a full disk the
    // file is cut short without an error. So its last grid is read back (readBackProblem)
    // before the frame is published under its name. Fuel goes last: it is usually the smallest
    // grid, and reading it back costs little (reading every grid back made a bake 1.6x slower).
    std::error_code ec;
    if (auto problem = readBackProblem(tmp, grids.back()->getName())) {
        // A full disk is the usual cause: say so in those words, measured before the partial file
        // goes (after it, the space it took is free again).
        std::error_code sizeError, spaceError;
        const std::uintmax_t written = fs::file_size(tmp, sizeError);
        const fs::space_info space = fs::space(tmp.parent_path().empty() ? fs::path(".") : tmp.parent_path(), spaceError);
        fs::remove(tmp, ec);
        if (!spaceError && space.available < (std::uintmax_t(1) << 20))
            throw BakeError(file.string() + ": the disk filled while this frame was being written (" +
                            (sizeError ? std::string("part of it") : byteSize(written)) + " written, " +
                            byteSize(space.available) +
                            " left); the partial frame was removed. Raise the voxel size, store half floats, "
                            "compress, bake fewer frames or free space");
        throw BakeError(tmp.string() + ": the file was cut short while writing (reading it back: " + *problem + ")");
    }
    fs::rename(tmp, file, ec);
    if (ec) {
        std::error_code ec2;
        fs::remove(tmp, ec2);
        throw BakeError(file.string() + ": cannot rename the temporary file into place: " + ec.message());
    }
    return true;
}

std::size_t removeStaleFrameTemporaries(const fs::path& dir, const std::string& sceneName) {
    // A frame's name is "<stem>.<digits>.vdb"; its temporaries are ".<frame name>.tmp-PID-N".
    const std::string stem = frameFileName(sceneName, 0);
    const std::string head = "." + stem.substr(0, stem.size() - std::string("0000.vdb").size());
    const std::string mark = ".vdb.tmp-";
    std::set<std::string> frames;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(head, 0) != 0) continue;
        const std::size_t at = name.find(mark, head.size());
        if (at == std::string::npos || at == head.size()) continue;
        const std::string digits = name.substr(head.size(), at - head.size());
        if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
        frames.insert(name.substr(1, at + 4 - 1));  // "<stem>.<digits>.vdb"
    }
    std::size_t removed = 0;
    for (const std::string& f : frames) removed += nodes::removeStaleTemporaries(dir / f);
    return removed;
}

std::string byteSize(std::uintmax_t bytes) {
    static const char* const units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
    double v = double(bytes);
    int u = 0;
    while (v >= 999.5 && u < 5) {
        v /= 1000.0;
        ++u;
    }
    char text[32];
    if (u == 0) std::snprintf(text, sizeof text, "%llu B", static_cast<unsigned long long>(bytes));
    else std::snprintf(text, sizeof text, v < 9.995 ? "%.2f %s" : v < 99.95 ? "%.1f %s" : "%.0f %s", v, units[u]);
    return text;
}

BakeResult bakeScene(const nodes::CompiledScene& scene, int firstFrame, int lastFrame, const fs::path& dir,
                     const BakeSettings& settings, const BakeCallback& progress) {
    if (firstFrame < 0 || lastFrame < firstFrame)
        throw BakeError("frame range " + std::to_string(firstFrame) + "-" + std::to_string(lastFrame) +
                        " is empty or negative (need 0 <= first <= last)");
    if (!(settings.voxelSize > 0.0f) || !std::isfinite(settings.voxelSize))
        throw BakeError("voxel size must be a positive number of metres, got " + std::to_string(settings.voxelSize));
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw BakeError(dir.string() + ": cannot create the output directory" + (ec ? ": " + ec.message() : ""));

    Simulation sim(scene.simulation);  // throws InvalidDescriptionError for a bad description

    BakeResult result;
    result.staleTemporariesRemoved = removeStaleFrameTemporaries(dir, scene.simulation.name);
    BakeProgress p;
    p.firstFrame = firstFrame;
    p.lastFrame = lastFrame;
    p.framesTotal = lastFrame - firstFrame + 1;
    const double totalWork = double(lastFrame) + double(p.framesTotal);
    double work = 0.0;
    auto report = [&]() {
        p.fraction = totalWork > 0 ? std::min(1.0, work / totalWork) : 1.0;
        return !progress || progress(p);
    };

    auto keep = [&](int frame, const fs::path& file) {
        result.frames.push_back(frame);
        result.files.push_back(file);
        std::error_code sizeError;
        const std::uintmax_t bytes = fs::file_size(file, sizeError);
        p.framesWritten = int(result.frames.size());
        p.lastFile = file;
        p.lastFrameBytes = sizeError ? 0 : bytes;
        p.bytesWritten += p.lastFrameBytes;
        result.bytesWritten = p.bytesWritten;
    };

    for (int frame = 0; frame <= lastFrame; ++frame) {
        p.frame = frame;
        if (frame > 0) {
            sim.step();
            work += 1.0;
        }
        if (!report()) {
            result.cancelled = true;
            return result;
        }
        if (frame < firstFrame) continue;
        const fs::path file = dir / frameFileName(scene.simulation.name, frame);
        bool cancelledInside = false;
        const bool written = writeFrame(sim, file, settings, [&]() {
            if (progress && !progress(p)) cancelledInside = true;
            return cancelledInside;
        });
        if (!written || cancelledInside) {
            // writeFrame left nothing behind when it returned false; when the callback asked
            // to stop after the rename, the frame is whole and is kept.
            if (written) keep(frame, file);
            result.cancelled = true;
            return result;
        }
        keep(frame, file);
        work += 1.0;
        const auto framesLeft = std::uintmax_t(lastFrame - frame);
        p.projectedBytes = p.bytesWritten + framesLeft * p.lastFrameBytes;
        if (settings.stopBeforeDiskFills && framesLeft > 0 && p.lastFrameBytes > 0) {
            std::uintmax_t freeBytes = 0;
            if (settings.freeBytes) {
                freeBytes = settings.freeBytes(dir);
            } else {
                std::error_code spaceError;
                const fs::space_info space = fs::space(dir, spaceError);
                freeBytes = spaceError ? std::numeric_limits<std::uintmax_t>::max() : space.available;
            }
            const std::uintmax_t need = framesLeft * p.lastFrameBytes;
            if (need > freeBytes)
                throw BakeError(dir.string() + ": the disk would fill: the " + std::to_string(framesLeft) +
                                " frame" + (framesLeft == 1 ? "" : "s") + " left need about " + byteSize(need) + " at " +
                                byteSize(p.lastFrameBytes) + " a frame (frame " + std::to_string(frame) + "'s size), and " +
                                byteSize(freeBytes) + " is free. Stopped after frame " + std::to_string(frame) +
                                "; raise the voxel size, store half floats, compress, bake fewer frames or free space");
        }
        if (!report()) {
            result.cancelled = true;
            return result;
        }
    }
    return result;
}

}  // namespace pyro::bake
