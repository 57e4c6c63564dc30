// OpenVDB bake: simulate a compiled scene and write one .vdb file per frame.
//
// Each file DIR/<name>.<frame, 4 digits>.vdb holds the grids Houdini and Blender expect:
//   density      FloatGrid, fog volume: smoke mass fraction
//   flame        FloatGrid, fog volume: flame mass fraction
//   fuel         FloatGrid, fog volume: fuel mass fraction
//   temperature  FloatGrid, fog volume: temperature above ambient in K (or absolute K, see
//                BakeSettings::absoluteTemperature)
//   vel          Vec3SGrid, contravariant-relative vectors: velocity in m/s
// The transform is a uniform linear transform with the bake voxel size (voxel centres at
// integer multiples of the voxel size, world units metres).
//
// Files are written to a temporary ".<file>.tmp-PID-N" beside them and renamed, so a file
// with the final name is always a whole frame, whatever happens (cancel, crash, full disk). A
// temporary left by a killed bake is removed by the next bake of the scene into the directory.
//
// No OpenVDB header is included here: openvdb.h is expensive and stays in the .cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pyrograph/nodes/scene.h"

namespace pyro {
class Simulation;
}

namespace pyro::bake {

// Misuse or an I/O failure: bad settings, an unwritable directory, a failed write.
class BakeError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct BakeSettings {
    float voxelSize = 0.05f;        // m, edge of a cubic voxel
    bool halfPrecision = false;     // store FloatGrids (and vel) as 16-bit half floats
    bool compress = true;           // Blosc (zip when Blosc is unavailable) + active-mask
    bool absoluteTemperature = false;  // false: T - T_ambient (background 0, fog volume)
    float tolerance = 1e-5f;        // dense values within this of 0 become inactive background
    // Refuse a frame whose dense resampling box would exceed this many voxels (memory guard).
    std::uint64_t maxVoxelsPerFrame = 512ull * 1024 * 1024;
    // Stop with a BakeError, before the disk fills, once the frames left would need more than
    // the free space at the size of the last frame written. Off: write until a write fails.
    bool stopBeforeDiskFills = true;
    // Bytes free for the bake in a directory; empty: std::filesystem::space(dir).available.
    std::function<std::uintmax_t(const std::filesystem::path&)> freeBytes;
};

// The version of the OpenVDB library the bake writes with, e.g. "10.0.1" (for About boxes).
std::string openVdbVersion();

// Settings from a compiled scene's Output node (voxel size, half, compression).
BakeSettings settingsFrom(const nodes::OutputSettings& output);

struct BakeProgress {
    int frame = 0;            // frame being simulated or written
    int firstFrame = 0, lastFrame = 0;
    int framesWritten = 0;    // whole frames on disk so far
    int framesTotal = 0;      // lastFrame - firstFrame + 1
    double fraction = 0.0;    // 0..1 over the whole bake (simulation of skipped frames included)
    std::filesystem::path lastFile;  // last file completed (empty until the first one)
    std::uintmax_t bytesWritten = 0;    // size of the whole frames on disk so far
    std::uintmax_t lastFrameBytes = 0;  // size of lastFile
    // bytesWritten plus the frames left at lastFrameBytes each (0 until the first frame)
    std::uintmax_t projectedBytes = 0;
};
// Return false to cancel. Called after every simulated frame and after every written file.
using BakeCallback = std::function<bool(const BakeProgress&)>;

struct BakeResult {
    bool cancelled = false;
    std::vector<int> frames;                    // frames written, each a whole file
    std::vector<std::filesystem::path> files;   // same order as frames
    std::uintmax_t bytesWritten = 0;            // their size in all
    std::size_t staleTemporariesRemoved = 0;    // temporaries of killed bakes of this scene removed first
};

// The file name of one frame: "<name>.<frame, zero padded to 4 digits>.vdb". Characters
// other than letters, digits, '-', '_' and '.' in the name are replaced by '_'; an empty
// name becomes "bake", and a name longer than kMaxFileStemLength is cut to that length.
inline constexpr std::size_t kMaxFileStemLength = 200;  // characters of the name kept in a frame's file name
std::string frameFileName(const std::string& name, int frame);

// Empty when `path` is a whole bake frame (it opens and holds exactly the five grids listed
// above); otherwise "<path>: <problem>". Never throws.
std::string checkFrameFile(const std::filesystem::path& path);

// "1.4 GB", "730 MB", "12 kB" (SI units, three significant figures at most) for progress lines.
std::string byteSize(std::uintmax_t bytes);

// Simulates `scene` from its initial state (frame 0) to lastFrame and writes frames
// firstFrame..lastFrame (0 <= firstFrame <= lastFrame) into `dir` (created if missing).
// Throws BakeError on bad arguments or an I/O failure (a disk about to fill included, see
// BakeSettings::stopBeforeDiskFills), pyro::InvalidDescriptionError when
// the scene's description is invalid. Cancellation is not an error: the result says
// cancelled and lists the whole frames written before it.
BakeResult bakeScene(const nodes::CompiledScene& scene, int firstFrame, int lastFrame,
                     const std::filesystem::path& dir, const BakeSettings& settings,
                     const BakeCallback& progress = {});

// Removes the temporaries that bakes of the scene `sceneName` killed while writing a frame
// left in `dir` (".<name>.<frame>.vdb.tmp-PID-N" of a process that no longer exists); those of
// running processes stay. Returns how many. bakeScene does this before its first frame.
std::size_t removeStaleFrameTemporaries(const std::filesystem::path& dir, const std::string& sceneName);
// Writes the current state of `sim` (its fluid and velocity grids) to `file`, atomically
// (a temporary beside it, then rename). Returns false without leaving any file behind if `cancel`
// returns true part way through. Throws BakeError on failure.
bool writeFrame(const Simulation& sim, const std::filesystem::path& file, const BakeSettings& settings,
                const std::function<bool()>& cancel = {});

}  // namespace pyro::bake
